/* Firmware in the loop: the generated arm controller (generated/c, ade_ctrl_step, float) on QEMU's
 * mps2-an386 (Cortex-M4F), one sensor frame in and one torque command out per 1 ms control cycle over
 * UART0, in lockstep with the MuJoCo simulation on the host (derive sim SCENARIO --pil, docs/pil.md).
 *
 * Link: a byte stream, carried by either of two of the board's devices, and the answers go back by the
 * one the frame came in by (the core sleeps in WFI with PRIMASK set: interrupts wake it, no handler runs):
 *   - the Ethernet controller (LAN9118 at 0x40200000, IRQ 13): each packet carries a piece of the
 *     stream, [destination MAC][source MAC][EtherType 0x88B5][stream length u16, big-endian][the bytes];
 *     the board sends one packet per frame. The default of the host (derive.sim.pil): QEMU's UART moves
 *     one byte per pass of its main loop, the controller a packet (docs/pil.md, "Speed");
 *   - CMSDK APB UART0 (0x40004000), a byte per RX interrupt (a one-byte receive buffer).
 * Frames are SLIP-delimited (END 0xC0, ESC 0xDB): a frame is
 * [type u8][len u8][payload: len bytes][CRC-16/CCITT-FALSE of type..payload, MSB first], little-endian
 * payloads, floats IEEE-754 binary32. The delimiter makes a truncated frame detectable without a timer
 * (its byte count does not match len) and the receiver resynchronises on the next END.
 *   host -> board  'K' config: arm u8, mode u8, feedforward u8, watchdog u8, then f32 kp[4] kd[4] ki[4]
 *                      i_max[4] tau_max[4] payload_kg period_s qd_alpha sensor_margin_rad
 *                      (ade_ctrl_check_config, then ade_ctrl_init); answered 'A' (the status, u8)
 *                  'S' sensor frame: seq u32, reference kind u8 (0 joint, 1 Cartesian, 2 joint at rest),
 *                      position sensors f32[4] (rad, sensor sign), torque sensors f32[4] (raw units),
 *                      the reference: joint q/qd/qdd f32[12], Cartesian p/pd f32[6] (m, m/s, base frame)
 *                      or, at rest, q f32[4]
 *                  'E' end of the session: answered 'R' (stack bytes, frames per link code, counts)
 *                  'P' probe: attempt u8, answered 'H' with the same byte (not counted): the host's
 *                      handshake, repeated until answered (a packet that reaches the Ethernet
 *                      controller before main() has enabled its receiver is dropped)
 *   board -> host  'C' command: seq u32, status u8 (ade_status, 0xFF: the controller did not run),
 *                      link u8 (LINK_*), flags u16 (ADE_CTRL_F_*), SysTick ticks of the previous cycle
 *                      (u32) and of this cycle's ade_ctrl_step (u32), tau f32[4] (N*m), q_ref f32[4]
 *                      (rad), integral f32[4]
 * Every frame received gets exactly one answer (lockstep: the host steps the simulation when it has it).
 * A rejected frame (LINK_* reason) leaves the controller untouched and repeats the last command
 * (zero-order hold for that cycle). A skipped sequence number is rejected and resynchronises: the next
 * frame in sequence after it is accepted.
 * Watchdog (config flag, off in lockstep: there the board's clock stands still while it waits for the
 * host, so a timeout on the host's silence has no meaning): TIMER0 ticks each millisecond of board time;
 * no accepted sensor frame for LINK_TIMEOUT_MS: the link is lost, the board runs the controller's
 * open-loop hold (ade_ctrl_step on an invalid frame: the feed-forward at the last valid pose, at rest,
 * plus the integral term; the fault latches, ADE_E_NONFINITE) and the command decays linearly from the
 * last one to that hold over LINK_DECAY_MS, one 'C' (LINK_LOST) per millisecond, until a new 'K'.
 *
 * Counting: SysTick on the processor clock, no interrupt, stopped while the core sleeps and restarted
 * when a frame is complete. Under QEMU -icount shift=5 it ticks 0.8 times per instruction
 * (tests/firmware/icount.c), so ticks / 0.8 = instructions, a lower bound on cycles. A cycle is counted
 * from the frame's END byte to the command ready to send: decode, length and sequence checks,
 * ade_ctrl_step, encode. The byte driver (UART and Ethernet register accesses, SLIP, the CRC computed as
 * the bytes arrive and leave) is not: on a board it is a DMA channel, a CRC unit and an idle-line
 * interrupt.
 * Stack: painted at boot, the deepest word written reported in 'R' (libm included).
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ade_arm.h"


/* ---- board: CMSDK APB UART0 and SysTick (ARMv7-M) ---- */
#define UART0_DATA (*(volatile uint32_t *)0x40004000u)
#define UART0_STATE (*(volatile uint32_t *)0x40004004u)
#define UART0_CTRL (*(volatile uint32_t *)0x40004008u)
#define UART0_BAUDDIV (*(volatile uint32_t *)0x40004010u)
#define UART_STATE_TXFULL 0x1u
#define UART_STATE_RXFULL 0x2u
#define UART_CTRL_TX_RX_EN 0x3u
#define UART0_INTCLEAR (*(volatile uint32_t *)0x4000400Cu)
#define UART_CTRL_RX_INTEN 0x8u
#define UART_INT_RX 0x2u
#define UART0_RX_IRQ 0u /* mps2-an385/an386: UART0 RX, TX = 1 */
#define TIMER0_CTRL (*(volatile uint32_t *)0x40000000u)
#define TIMER0_RELOAD (*(volatile uint32_t *)0x40000008u)
#define TIMER0_VALUE (*(volatile uint32_t *)0x40000004u)
#define TIMER0_INTSTATUS (*(volatile uint32_t *)0x4000000Cu)
#define TIMER0_INTCLEAR (*(volatile uint32_t *)0x4000000Cu)
#define TIMER_CTRL_EN_IRQ 0x9u
#define TIMER0_IRQ 8u
#define NVIC_ISER0 (*(volatile uint32_t *)0xE000E100u)
#define NVIC_ICPR0 (*(volatile uint32_t *)0xE000E280u)
#define ETH_BASE 0x40200000u /* LAN9118 (a LAN9220 on the board), 32-bit register access */
#define ETH_REG(off) (*(volatile uint32_t *)(ETH_BASE + (off)))
#define ETH_RX_DATA ETH_REG(0x00u)
#define ETH_TX_DATA ETH_REG(0x20u)
#define ETH_RX_STATUS ETH_REG(0x40u)
#define ETH_TX_STATUS ETH_REG(0x48u)
#define ETH_IRQ_CFG ETH_REG(0x54u)
#define ETH_INT_STS ETH_REG(0x58u)
#define ETH_INT_EN ETH_REG(0x5Cu)
#define ETH_TX_CFG ETH_REG(0x70u)
#define ETH_RX_FIFO_INF ETH_REG(0x7Cu)
#define ETH_TX_FIFO_INF ETH_REG(0x80u)
#define ETH_MAC_CSR_CMD ETH_REG(0xA4u)
#define ETH_MAC_CSR_DATA ETH_REG(0xA8u)
#define ETH_IRQ_ACTIVE_HIGH 0x111u /* IRQ_EN | IRQ_POL | IRQ_TYPE (push-pull) */
#define ETH_INT_RSFL 0x8u          /* a packet's status in the RX status FIFO */
#define ETH_TX_ON 0x2u
#define ETH_MAC_CSR_BUSY 0x80000000u
#define ETH_MAC_CR 1u
#define ETH_MAC_CR_ON 0x0014000Cu /* full duplex, promiscuous (the host's address is not configured), TX, RX */
#define ETH_TX_FIRST_LAST 0x3000u /* TX command A: the first and the last segment of a packet */
#define ETH_STATUS_LEN(s) (((s) >> 16) & 0x3FFFu) /* bytes, the frame check sequence included */
#define ETH_COUNT(inf) (((inf) >> 16) & 0xFFu)     /* entries in a status FIFO */
#define ETH_FCS_LEN 4u
#define ETH_HEAD_LEN 16u /* two MAC addresses, EtherType, the stream length */
#define ETH_TYPE 0x88B5u /* IEEE 802 local experimental EtherType 1 */
#define ETH_RX_MAX 512u /* a packet of the host: at most 256 stream bytes (derive.sim.pil.ETH_CHUNK) */
#define ETH_TX_MAX 320u /* an answer: at most 2 x (header, the longest payload, CRC) + END, escaped */
#define ETH0_IRQ 13u
#define UART_BAUDDIV_MIN 16u /* 25 MHz / 16 = 1.5625 Mbaud: QEMU does not model line timing */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_MASK 0xFFFFFFu
#define SYST_ENABLE_CPU_CLOCK 5u /* enable, processor clock, no interrupt */
#define TICKS_PER_MS 25000u      /* the 25 MHz system clock of mps2-an386 */

/* ---- link ---- */
#define SLIP_END 0xC0u
#define SLIP_ESC 0xDBu
#define SLIP_ESC_END 0xDCu
#define SLIP_ESC_ESC 0xDDu
#define FRAME_MAX 128u
#define LINK_OK 0u
#define LINK_BAD_CRC 1u
#define LINK_TRUNCATED 2u /* byte count != header length + 4, or a length the type does not have */
#define LINK_SEQ_REPEATED 3u
#define LINK_SEQ_SKIPPED 4u /* rejected; the next frame in sequence after it is accepted */
#define LINK_BAD_FRAME 5u   /* unknown type or reference kind, or sensors before a config */
#define LINK_LOST 6u
#define LINK_CODES 7u
#define LINK_TIMEOUT_MS 50u
#define LINK_DECAY_MS 100u
#define STATUS_NOT_RUN 0xFFu
#define SEQ_NONE 0xFFFFFFFFu
#define CONFIG_LEN 100u
#define SENSOR_HEAD_LEN 37u /* seq, reference kind, 8 sensors */
#define REF_JOINT_AT_REST 2u /* a joint reference with qd = qdd = 0: only q is sent */
#define COMMAND_LEN 64u
#define REPORT_LEN 44u
#define PROBE_LEN 1u
#define STACK_PAINT 0xC5A5C5A5u


extern uint32_t __StackLimit, __StackTop;

static const uint16_t crc_table[256] = {
    0x0000u, 0x1021u, 0x2042u, 0x3063u, 0x4084u, 0x50A5u, 0x60C6u, 0x70E7u,
    0x8108u, 0x9129u, 0xA14Au, 0xB16Bu, 0xC18Cu, 0xD1ADu, 0xE1CEu, 0xF1EFu,
    0x1231u, 0x0210u, 0x3273u, 0x2252u, 0x52B5u, 0x4294u, 0x72F7u, 0x62D6u,
    0x9339u, 0x8318u, 0xB37Bu, 0xA35Au, 0xD3BDu, 0xC39Cu, 0xF3FFu, 0xE3DEu,
    0x2462u, 0x3443u, 0x0420u, 0x1401u, 0x64E6u, 0x74C7u, 0x44A4u, 0x5485u,
    0xA56Au, 0xB54Bu, 0x8528u, 0x9509u, 0xE5EEu, 0xF5CFu, 0xC5ACu, 0xD58Du,
    0x3653u, 0x2672u, 0x1611u, 0x0630u, 0x76D7u, 0x66F6u, 0x5695u, 0x46B4u,
    0xB75Bu, 0xA77Au, 0x9719u, 0x8738u, 0xF7DFu, 0xE7FEu, 0xD79Du, 0xC7BCu,
    0x48C4u, 0x58E5u, 0x6886u, 0x78A7u, 0x0840u, 0x1861u, 0x2802u, 0x3823u,
    0xC9CCu, 0xD9EDu, 0xE98Eu, 0xF9AFu, 0x8948u, 0x9969u, 0xA90Au, 0xB92Bu,
    0x5AF5u, 0x4AD4u, 0x7AB7u, 0x6A96u, 0x1A71u, 0x0A50u, 0x3A33u, 0x2A12u,
    0xDBFDu, 0xCBDCu, 0xFBBFu, 0xEB9Eu, 0x9B79u, 0x8B58u, 0xBB3Bu, 0xAB1Au,
    0x6CA6u, 0x7C87u, 0x4CE4u, 0x5CC5u, 0x2C22u, 0x3C03u, 0x0C60u, 0x1C41u,
    0xEDAEu, 0xFD8Fu, 0xCDECu, 0xDDCDu, 0xAD2Au, 0xBD0Bu, 0x8D68u, 0x9D49u,
    0x7E97u, 0x6EB6u, 0x5ED5u, 0x4EF4u, 0x3E13u, 0x2E32u, 0x1E51u, 0x0E70u,
    0xFF9Fu, 0xEFBEu, 0xDFDDu, 0xCFFCu, 0xBF1Bu, 0xAF3Au, 0x9F59u, 0x8F78u,
    0x9188u, 0x81A9u, 0xB1CAu, 0xA1EBu, 0xD10Cu, 0xC12Du, 0xF14Eu, 0xE16Fu,
    0x1080u, 0x00A1u, 0x30C2u, 0x20E3u, 0x5004u, 0x4025u, 0x7046u, 0x6067u,
    0x83B9u, 0x9398u, 0xA3FBu, 0xB3DAu, 0xC33Du, 0xD31Cu, 0xE37Fu, 0xF35Eu,
    0x02B1u, 0x1290u, 0x22F3u, 0x32D2u, 0x4235u, 0x5214u, 0x6277u, 0x7256u,
    0xB5EAu, 0xA5CBu, 0x95A8u, 0x8589u, 0xF56Eu, 0xE54Fu, 0xD52Cu, 0xC50Du,
    0x34E2u, 0x24C3u, 0x14A0u, 0x0481u, 0x7466u, 0x6447u, 0x5424u, 0x4405u,
    0xA7DBu, 0xB7FAu, 0x8799u, 0x97B8u, 0xE75Fu, 0xF77Eu, 0xC71Du, 0xD73Cu,
    0x26D3u, 0x36F2u, 0x0691u, 0x16B0u, 0x6657u, 0x7676u, 0x4615u, 0x5634u,
    0xD94Cu, 0xC96Du, 0xF90Eu, 0xE92Fu, 0x99C8u, 0x89E9u, 0xB98Au, 0xA9ABu,
    0x5844u, 0x4865u, 0x7806u, 0x6827u, 0x18C0u, 0x08E1u, 0x3882u, 0x28A3u,
    0xCB7Du, 0xDB5Cu, 0xEB3Fu, 0xFB1Eu, 0x8BF9u, 0x9BD8u, 0xABBBu, 0xBB9Au,
    0x4A75u, 0x5A54u, 0x6A37u, 0x7A16u, 0x0AF1u, 0x1AD0u, 0x2AB3u, 0x3A92u,
    0xFD2Eu, 0xED0Fu, 0xDD6Cu, 0xCD4Du, 0xBDAAu, 0xAD8Bu, 0x9DE8u, 0x8DC9u,
    0x7C26u, 0x6C07u, 0x5C64u, 0x4C45u, 0x3CA2u, 0x2C83u, 0x1CE0u, 0x0CC1u,
    0xEF1Fu, 0xFF3Eu, 0xCF5Du, 0xDF7Cu, 0xAF9Bu, 0xBFBAu, 0x8FD9u, 0x9FF8u,
    0x6E17u, 0x7E36u, 0x4E55u, 0x5E74u, 0x2E93u, 0x3EB2u, 0x0ED1u, 0x1EF0u,
};

/* CRC-16/CCITT-FALSE (polynomial 0x1021, initial 0xFFFF, no reflection, no final xor), one byte: the
 * byte driver runs it as bytes arrive and leave (where a board would use its CRC unit). Over a frame
 * with its CRC appended most significant byte first, the CRC is 0. */
#define CRC_INIT 0xFFFFu
static uint32_t crc_byte(uint32_t crc, uint8_t b)
{
    return ((crc << 8) ^ crc_table[((crc >> 8) ^ b) & 0xFFu]) & 0xFFFFu;
}

typedef struct {
    uint8_t buf[FRAME_MAX];
    uint32_t n, crc; /* crc: of every byte received, the frame's own CRC included (0 when intact) */
    int esc, overflow;
} rx_frame;

static rx_frame rx;
static uint8_t tx[FRAME_MAX];
static ade_ctrl_config cfg;
static ade_ctrl_state st;
static ade_ctrl_sensors in;
static ade_ctrl_ref ref;
static ade_ctrl_output out;
static ade_arm arm;
static int configured, have_seq, have_cmd;
static uint32_t last_seq, cycle_ticks, step_ticks, max_cycle_ticks, overhead;
static uint32_t counters[LINK_CODES];
static ade_real tau_cmd[4], tau_at_loss[4];

/* The link watchdog (enabled by the config frame): TIMER0 ticks every millisecond of board time. */
static int watchdog;
static uint32_t since_accept_ms, decay_ms;

static uint32_t ticks(uint32_t t0, uint32_t t1)
{
    const uint32_t t = (t0 - t1) & SYST_MASK;
    return t > overhead ? t - overhead : 0u;
}

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static void get_reals(ade_real *dst, const uint8_t *p, unsigned n)
{
    memcpy(dst, p, n * sizeof(float)); /* the M4 is little-endian, ade_real is float */
}

static void put_reals(uint8_t *p, const ade_real *src, unsigned n)
{
    memcpy(p, src, n * sizeof(float));
}

/* ---- byte I/O (not counted) ---- */
/* The device the frame being answered came by: the answer goes back by it. */
static int via_eth;
/* The stream bytes of the last Ethernet packet received, [eth_in_pos, eth_in_n) still to read; a packet
 * being sent (words: the controller's FIFOs take 32-bit words, little-endian). */
static uint32_t eth_in[ETH_RX_MAX / 4u], eth_out[ETH_TX_MAX / 4u];
static uint32_t eth_in_pos, eth_in_n, eth_out_n;

static uint8_t eth_byte(const uint32_t *words, uint32_t i)
{
    return (uint8_t)(words[i / 4u] >> (8u * (i % 4u)));
}

static void eth_put(uint32_t i, uint8_t b)
{
    const uint32_t shift = 8u * (i % 4u);
    eth_out[i / 4u] = (eth_out[i / 4u] & ~(0xFFu << shift)) | ((uint32_t)b << shift);
}

static void eth_mac_write(uint32_t reg, uint32_t value)
{
    while ((ETH_MAC_CSR_CMD & ETH_MAC_CSR_BUSY) != 0u) {
    }
    ETH_MAC_CSR_DATA = value;
    ETH_MAC_CSR_CMD = ETH_MAC_CSR_BUSY | reg;
    while ((ETH_MAC_CSR_CMD & ETH_MAC_CSR_BUSY) != 0u) {
    }
}

/* Receiver and transmitter on, an interrupt (active high) per packet received. */
static void eth_init(void)
{
    ETH_IRQ_CFG = ETH_IRQ_ACTIVE_HIGH;
    ETH_INT_EN = ETH_INT_RSFL;
    ETH_TX_CFG = ETH_TX_ON;
    eth_mac_write(ETH_MAC_CR, ETH_MAC_CR_ON);
}

/* The next packet out of the RX FIFOs into eth_in; its stream bytes made the next to read, or none if
 * it is not one of the link's (another EtherType, a length beyond the packet). The interrupt is
 * acknowledged first: a packet arriving from here on raises it again. */
static void eth_receive(void)
{
    const uint32_t len = ETH_STATUS_LEN(ETH_RX_STATUS);
    const uint32_t words = (len + 3u) / 4u;
    uint32_t i, n;
    ETH_INT_STS = ETH_INT_RSFL;
    NVIC_ICPR0 = 1u << ETH0_IRQ;
    for (i = 0; i < words; ++i) { /* the whole packet leaves the FIFO, whatever is kept of it */
        const uint32_t w = ETH_RX_DATA;
        if (i < ETH_RX_MAX / 4u) {
            eth_in[i] = w;
        }
    }
    eth_in_pos = eth_in_n = 0u;
    if (len < ETH_HEAD_LEN + ETH_FCS_LEN || len > ETH_RX_MAX) {
        return;
    }
    n = ((uint32_t)eth_byte(eth_in, 14u) << 8) | eth_byte(eth_in, 15u);
    if ((((uint32_t)eth_byte(eth_in, 12u) << 8) | eth_byte(eth_in, 13u)) != ETH_TYPE ||
        n > len - ETH_HEAD_LEN - ETH_FCS_LEN) {
        return;
    }
    eth_in_pos = ETH_HEAD_LEN;
    eth_in_n = ETH_HEAD_LEN + n;
}

/* A byte of the stream if one has arrived (1), by either device. */
static int next_byte(uint8_t *b)
{
    for (;;) {
        if (eth_in_pos < eth_in_n) {
            *b = eth_byte(eth_in, eth_in_pos++);
            via_eth = 1;
            return 1;
        }
        if ((UART0_STATE & UART_STATE_RXFULL) != 0u) {
            *b = (uint8_t)UART0_DATA;
            UART0_INTCLEAR = UART_INT_RX; /* then the NVIC: a byte arriving now is seen by the RXFULL test */
            NVIC_ICPR0 = 1u << UART0_RX_IRQ;
            via_eth = 0;
            return 1;
        }
        if (ETH_COUNT(ETH_RX_FIFO_INF) == 0u) {
            return 0;
        }
        eth_receive();
    }
}

/* The answer's packet: the addresses (locally administered: host ...01, board ...02), the EtherType. */
static void eth_begin(void)
{
    static const uint8_t head[14] = {0x02u, 0xADu, 0xE0u, 0u, 0u, 1u, 0x02u, 0xADu, 0xE0u, 0u, 0u, 2u,
                                     (uint8_t)(ETH_TYPE >> 8), (uint8_t)ETH_TYPE};
    uint32_t i;
    for (i = 0; i < sizeof head; ++i) {
        eth_put(i, head[i]);
    }
    eth_out_n = ETH_HEAD_LEN;
}

/* The packet out: TX command A and B (one segment), the words; its TX status popped (unused). */
static void eth_send(void)
{
    const uint32_t n = eth_out_n - ETH_HEAD_LEN;
    uint32_t i;
    eth_put(14u, (uint8_t)(n >> 8));
    eth_put(15u, (uint8_t)n);
    ETH_TX_DATA = ETH_TX_FIRST_LAST | eth_out_n;
    ETH_TX_DATA = eth_out_n;
    for (i = 0; i < (eth_out_n + 3u) / 4u; ++i) {
        ETH_TX_DATA = eth_out[i];
    }
    while (ETH_COUNT(ETH_TX_FIFO_INF) != 0u) {
        (void)ETH_TX_STATUS;
    }
}

static void send_byte(uint8_t b)
{
    if (via_eth) {
        if (eth_out_n < ETH_TX_MAX) {
            eth_put(eth_out_n++, b);
        }
        return;
    }
    while ((UART0_STATE & UART_STATE_TXFULL) != 0u) {
    }
    UART0_DATA = b;
}

static void send_escaped(uint8_t b)
{
    if (b == SLIP_END || b == SLIP_ESC) {
        send_byte(SLIP_ESC);
        send_byte(b == SLIP_END ? SLIP_ESC_END : SLIP_ESC_ESC);
    } else {
        send_byte(b);
    }
}

/* tx[0..n): type, length, payload; the CRC is computed as the bytes leave, appended MSB first. Over
 * Ethernet the frame is one packet. */
static void send_frame(uint32_t n)
{
    uint32_t i, crc = CRC_INIT;
    if (via_eth) {
        eth_begin();
    }
    for (i = 0; i < n; ++i) {
        crc = crc_byte(crc, tx[i]);
        send_escaped(tx[i]);
    }
    send_escaped((uint8_t)(crc >> 8));
    send_escaped((uint8_t)crc);
    send_byte(SLIP_END);
    if (via_eth) {
        eth_send();
    }
}

/* Sleep until an interrupt is pending (PRIMASK is set: interrupts wake the core but are not taken).
 * SysTick stops meanwhile, so that it counts only the instructions the core executes and, with the
 * watchdog off, no emulated timer runs while the board waits: its clock stands still until the host's
 * bytes arrive (lockstep under QEMU -icount sleep=off). */
static void sleep_until_event(void)
{
    SYST_CSR = 0u;
    __asm volatile("dsb\n\twfi" ::: "memory");
    SYST_CSR = SYST_ENABLE_CPU_CLOCK;
}

/* A millisecond of board time has passed (the watchdog's timer wrapped): acknowledged. */
static int watchdog_tick(void)
{
    if (!watchdog || (TIMER0_INTSTATUS & 1u) == 0u) {
        return 0;
    }
    TIMER0_INTCLEAR = 1u;
    NVIC_ICPR0 = 1u << TIMER0_IRQ;
    since_accept_ms += since_accept_ms < 0xFFFFu ? 1u : 0u;
    return 1;
}

static void rx_reset(void)
{
    rx.n = 0u;
    rx.crc = CRC_INIT;
    rx.esc = rx.overflow = 0;
}

/* Wait for a frame (1) or, with the link lost, for the next millisecond of board time (0). A frame
 * being received when a millisecond passes is kept: its next bytes continue it. */
static int receive_frame(void)
{
    for (;;) {
        uint8_t b;
        while (!next_byte(&b)) {
            if (watchdog_tick() && have_cmd && since_accept_ms >= LINK_TIMEOUT_MS) {
                return 0;
            }
            /* an interrupt pending since the test wakes the core at once */
            if (!(watchdog && (TIMER0_INTSTATUS & 1u))) {
                sleep_until_event();
            }
        }
        if (b == SLIP_END) {
            if (rx.n != 0u || rx.overflow) {
                return 1; /* main() resets rx once the frame is handled */
            }
            continue; /* an END opening a frame */
        }
        if (rx.esc) {
            b = b == SLIP_ESC_END ? SLIP_END : b == SLIP_ESC_ESC ? SLIP_ESC : b;
            rx.esc = 0;
        } else if (b == SLIP_ESC) {
            rx.esc = 1;
            continue;
        }
        rx.crc = crc_byte(rx.crc, b);
        if (rx.n < FRAME_MAX) {
            rx.buf[rx.n++] = b;
        } else {
            rx.overflow = 1;
        }
    }
}

/* ---- frames ---- */
/* The frame in tx: its length without the CRC (send_frame appends it). */
static uint32_t finish(uint8_t type, uint32_t len)
{
    tx[0] = type;
    tx[1] = (uint8_t)len;
    return len + 2u;
}

static uint32_t command(uint32_t seq, uint8_t status, uint8_t link)
{
    uint8_t *p = tx + 2;
    put_u32(p, seq);
    p[4] = status;
    p[5] = link;
    p[6] = (uint8_t)out.flags;
    p[7] = (uint8_t)(out.flags >> 8);
    put_u32(p + 8, cycle_ticks);
    put_u32(p + 12, step_ticks);
    put_reals(p + 16, tau_cmd, 4);
    put_reals(p + 32, out.q_ref, 4);
    put_reals(p + 48, out.integral, 4);
    counters[link] += 1u;
    return finish('C', COMMAND_LEN);
}

static uint32_t configure(const uint8_t *p)
{
    ade_ctrl_config c;
    ade_real v[24];
    ade_status s;
    unsigned i;
    get_reals(v, p + 4, 24u);
    c.mode = p[1];
    c.feedforward = p[2];
    for (i = 0; i < 4; ++i) {
        c.kp[i] = v[i];
        c.kd[i] = v[4 + i];
        c.ki[i] = v[8 + i];
        c.i_max[i] = v[12 + i];
        c.tau_max[i] = v[16 + i];
    }
    c.payload_kg = v[20];
    c.period_s = v[21];
    c.qd_alpha = v[22];
    c.sensor_margin_rad = v[23];
    s = p[0] > 1u ? ADE_E_ARG : ade_ctrl_check_config((ade_arm)p[0], &c);
    if (s == ADE_OK) {
        arm = (ade_arm)p[0];
        cfg = c;
        (void)ade_ctrl_init(arm, &st);
        memset(&out, 0, sizeof out);
        memset(tau_cmd, 0, sizeof tau_cmd);
        configured = 1;
        have_seq = have_cmd = 0;
        since_accept_ms = 0u;
        decay_ms = 0u;
        watchdog = p[3] != 0u;
        TIMER0_CTRL = 0u;
        TIMER0_INTCLEAR = 1u;
        if (watchdog) { /* a millisecond of board time per wrap */
            TIMER0_RELOAD = TICKS_PER_MS - 1u;
            TIMER0_VALUE = TICKS_PER_MS - 1u;
            TIMER0_CTRL = TIMER_CTRL_EN_IRQ;
        }
        NVIC_ICPR0 = 1u << TIMER0_IRQ;
    }
    tx[2] = (uint8_t)s;
    return finish('A', 1u);
}

/* The payload length of a sensor frame with reference kind ``kind`` (0: not a kind). */
static uint32_t sensor_len(uint8_t kind)
{
    return kind == ADE_CTRL_REF_JOINT ? SENSOR_HEAD_LEN + 48u
         : kind == ADE_CTRL_REF_CARTESIAN ? SENSOR_HEAD_LEN + 24u
         : kind == REF_JOINT_AT_REST ? SENSOR_HEAD_LEN + 16u : 0u;
}

static uint32_t sensors(const uint8_t *p, uint32_t len)
{
    const uint32_t seq = get_u32(p);
    const uint8_t kind = p[4];
    const uint8_t *r = p + SENSOR_HEAD_LEN;
    uint32_t t0, t1;
    ade_status s;
    unsigned i;
    if (!configured || sensor_len(kind) == 0u) {
        return command(seq, STATUS_NOT_RUN, LINK_BAD_FRAME);
    }
    if (len != sensor_len(kind)) {
        return command(seq, STATUS_NOT_RUN, LINK_TRUNCATED);
    }
    if (have_seq && seq == last_seq) {
        return command(seq, STATUS_NOT_RUN, LINK_SEQ_REPEATED);
    }
    if (have_seq && seq != last_seq + 1u) {
        last_seq = seq; /* resynchronise: the frame after this one is in sequence */
        return command(seq, STATUS_NOT_RUN, LINK_SEQ_SKIPPED);
    }
    have_seq = 1;
    last_seq = seq;
    get_reals(in.position_rad, p + 5, 4u);
    get_reals(in.torque_raw, p + 21, 4u);
    if (kind == ADE_CTRL_REF_CARTESIAN) {
        ref.kind = ADE_CTRL_REF_CARTESIAN;
        get_reals(ref.p, r, 3u);
        get_reals(ref.pd, r + 12u, 3u);
    } else {
        ref.kind = ADE_CTRL_REF_JOINT;
        get_reals(ref.q, r, 4u);
        if (kind == ADE_CTRL_REF_JOINT) {
            get_reals(ref.qd, r + 16u, 4u);
            get_reals(ref.qdd, r + 32u, 4u);
        } else {
            memset(ref.qd, 0, sizeof ref.qd);
            memset(ref.qdd, 0, sizeof ref.qdd);
        }
    }
    step_ticks = 0u;
    t0 = SYST_CVR;
    s = ade_ctrl_step(&st, &cfg, &in, &ref, &out);
    t1 = SYST_CVR;
    step_ticks = ticks(t0, t1);
    if (s != ADE_E_ARG) { /* ADE_E_ARG wrote nothing: keep the last command */
        for (i = 0; i < 4; ++i) {
            tau_cmd[i] = out.tau[i];
        }
    }
    have_cmd = 1;
    since_accept_ms = 0u;
    decay_ms = 0u;
    return command(seq, (uint8_t)s, LINK_OK);
}

/* One millisecond of lost link: the open-loop hold, the command decaying to it linearly. */
static uint32_t link_lost(void)
{
    ade_status s;
    unsigned i;
    if (decay_ms == 0u) {
        memcpy(tau_at_loss, tau_cmd, sizeof tau_cmd);
    }
    for (i = 0; i < 4; ++i) {
        in.position_rad[i] = (ade_real)NAN;
        in.torque_raw[i] = (ade_real)NAN;
    }
    s = ade_ctrl_step(&st, &cfg, &in, &ref, &out);
    if (s != ADE_E_ARG) {
        const ade_real w = decay_ms >= LINK_DECAY_MS ? (ade_real)0 : (ade_real)(LINK_DECAY_MS - decay_ms) / (ade_real)LINK_DECAY_MS;
        for (i = 0; i < 4; ++i) {
            tau_cmd[i] = out.tau[i] + w * (tau_at_loss[i] - out.tau[i]);
        }
    }
    decay_ms += decay_ms < LINK_DECAY_MS ? 1u : 0u;
    return command(SEQ_NONE, (uint8_t)s, LINK_LOST);
}

static uint32_t stack_used(void)
{
    const uint32_t *p = &__StackLimit;
    while (p < &__StackTop && *p == STACK_PAINT) {
        ++p;
    }
    return (uint32_t)((uintptr_t)&__StackTop - (uintptr_t)p);
}

static uint32_t report(void)
{
    uint8_t *p = tx + 2;
    unsigned i;
    put_u32(p, stack_used());
    for (i = 0; i < LINK_CODES; ++i) {
        put_u32(p + 4u + 4u * i, counters[i]);
    }
    put_u32(p + 32, cycle_ticks);
    put_u32(p + 36, max_cycle_ticks);
    put_u32(p + 40, overhead);
    return finish('R', REPORT_LEN);
}

/* A received frame: its answer in tx (length returned); *end set by 'E'. */
static uint32_t handle(int *end)
{
    const uint8_t *f = rx.buf;
    const uint32_t len = f[1];
    if (rx.overflow || rx.n < 4u || rx.n != len + 4u) {
        return command(SEQ_NONE, STATUS_NOT_RUN, LINK_TRUNCATED);
    }
    if (rx.crc != 0u) {
        return command(SEQ_NONE, STATUS_NOT_RUN, LINK_BAD_CRC);
    }
    switch (f[0]) {
    case 'S':
        return sensors(f + 2, len);
    case 'K':
        return len == CONFIG_LEN ? configure(f + 2) : command(SEQ_NONE, STATUS_NOT_RUN, LINK_TRUNCATED);
    case 'E':
        *end = 1;
        return report();
    case 'P':
        if (len != PROBE_LEN) {
            return command(SEQ_NONE, STATUS_NOT_RUN, LINK_TRUNCATED);
        }
        tx[2] = f[2];
        return finish('H', PROBE_LEN);
    default:
        return command(SEQ_NONE, STATUS_NOT_RUN, LINK_BAD_FRAME);
    }
}

static void paint_stack(void)
{
    uint32_t *sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    for (volatile uint32_t *p = &__StackLimit; p < sp - 16; ++p) {
        *p = STACK_PAINT;
    }
}

int main(void)
{
    uint32_t best = SYST_MASK;
    int k, end = 0;
    paint_stack();
    __asm volatile("cpsid i" ::: "memory"); /* interrupts wake the core (WFI), never run a handler */
    UART0_BAUDDIV = UART_BAUDDIV_MIN;
    UART0_CTRL = UART_CTRL_TX_RX_EN | UART_CTRL_RX_INTEN;
    eth_init();
    NVIC_ISER0 = (1u << UART0_RX_IRQ) | (1u << ETH0_IRQ) | (1u << TIMER0_IRQ);
    SYST_RVR = SYST_MASK;
    SYST_CVR = 0u;
    SYST_CSR = SYST_ENABLE_CPU_CLOCK;
    for (k = 0; k < 16; ++k) { /* the cost of the measurement itself */
        const uint32_t t0 = SYST_CVR, t1 = SYST_CVR;
        best = ((t0 - t1) & SYST_MASK) < best ? (t0 - t1) & SYST_MASK : best;
    }
    overhead = best;
    rx_reset();
    while (!end) {
        uint32_t n, t0, t1;
        if (!receive_frame()) {
            send_frame(link_lost());
            continue;
        }
        /* SysTick restarted here, a fixed number of instructions before every reading of the cycle: the
         * phase of its 25 MHz ticks against the instructions (0.8 ticks each) is the same every cycle, so
         * the counts do not depend on how long the board polled before the frame came */
        SYST_CSR = 0u;
        SYST_CVR = 0u;
        SYST_CSR = SYST_ENABLE_CPU_CLOCK;
        t0 = SYST_CVR;
        n = handle(&end);
        t1 = SYST_CVR;
        rx_reset();
        cycle_ticks = ticks(t0, t1);
        max_cycle_ticks = cycle_ticks > max_cycle_ticks ? cycle_ticks : max_cycle_ticks;
        send_frame(n);
    }
    return 0;
}
