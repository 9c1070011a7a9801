/* The controller's control cycle on the emulated Cortex-M4F (QEMU mps2-an386): instructions and stack of
 * ade_ctrl_step per cycle, by cycle type.
 *
 * QEMU runs with `-icount shift=5` (tests/firmware/icount.c explains the SysTick count: 0.8 ticks per
 * instruction); the counts are instruction counts, a lower bound on cycles. The stack of every call is
 * measured by painting below the caller's frame and finding the deepest word written (libm included).
 * The arm is not simulated here: each frame reads back the previous cycle's joint reference through
 * ade_q_to_sensor (perfect tracking), which puts ade_ik on its tracking path as in closed loop.
 * Cycle types: "joint" (a joint reference: the hold), "cartesian" (a 20 cm line over 2000 cycles,
 * minimum-jerk), "fault" (a NaN sensor frame, then the latched hold). Prints:
 *   CTRL <type> <cycles> <mean instructions> <max instructions>
 *   STACK ade_ctrl_step <deepest bytes>
 *   CTRL_FAILS <count>     (statuses other than expected, or a non-finite or unsaturated command)
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "ade_arm.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_MASK 0xFFFFFFu
#define PAINT_WORDS 1024u /* 4 KiB painted below the caller */
#define PAINT 0xC5A5C5A5u
#define N_LINE 2000
#define N_HOLD 200
#define N_FAULT 50

typedef struct {
    const char *name;
    uint64_t sum;
    uint32_t max;
    unsigned n;
} stat;

static uint32_t overhead, stack_max;
static unsigned fails;

static ade_ctrl_config cfg;
static ade_ctrl_state st;
static ade_ctrl_sensors in;
static ade_ctrl_ref ref;
static ade_ctrl_output out;

static uint32_t ticks(uint32_t t0, uint32_t t1) { return (t0 - t1) & SYST_MASK; }

static __attribute__((noinline)) ade_status measured_step(stat *s)
{
    uint32_t *sp, t0, t1, t;
    ade_status status;
    __asm volatile("mov %0, sp" : "=r"(sp));
    volatile uint32_t *bottom = sp - PAINT_WORDS;
    for (volatile uint32_t *p = bottom; p < sp - 1; ++p) {
        *p = PAINT;
    }
    t0 = SYST_CVR;
    status = ade_ctrl_step(&st, &cfg, &in, &ref, &out);
    t1 = SYST_CVR;
    volatile uint32_t *p = bottom;
    while (p < sp && *p == PAINT) {
        ++p;
    }
    if ((uint32_t)((uintptr_t)sp - (uintptr_t)p) > stack_max) {
        stack_max = (uint32_t)((uintptr_t)sp - (uintptr_t)p);
    }
    t = ticks(t0, t1);
    t = t > overhead ? t - overhead : 0u;
    s->sum += t;
    s->max = t > s->max ? t : s->max;
    s->n += 1u;
    return status;
}

static void check_out(ade_status got, ade_status want)
{
    int i;
    if (got != want) {
        ++fails;
    }
    for (i = 0; i < 4; ++i) {
        if (!isfinite(out.tau[i]) || fabs((double)out.tau[i]) > (double)cfg.tau_max[i]) {
            ++fails;
        }
    }
}

/* the frame of joint angles q (perfect tracking): position sensors from q, torque sensors from the last command */
static void frame_at(const ade_real q[4])
{
    if (ade_q_to_sensor(ADE_LEFT, q, in.position_rad) != ADE_OK
        || ade_torque_to_sensor(ADE_LEFT, out.tau, in.torque_raw) != ADE_OK) {
        ++fails;
    }
}

static void report(const stat *s)
{
    printf("CTRL %s %u %.0f %.0f\n", s->name, s->n, (double)s->sum / (double)s->n / 0.8, (double)s->max / 0.8);
}

int main(void)
{
    static const ade_real hold[4] = {(ade_real)0.2, (ade_real)1.3, (ade_real)-0.3, (ade_real)0.8};
    static const ade_real line_q0[4] = {(ade_real)0.3, (ade_real)1.0, (ade_real)-0.4, (ade_real)0.9};
    stat joint = {"joint", 0, 0, 0}, cart = {"cartesian", 0, 0, 0}, fault = {"fault", 0, 0, 0};
    ade_real T[16], p0[3];
    uint32_t best = SYST_MASK;
    int k, i;
    SYST_RVR = SYST_MASK;
    SYST_CVR = 0u;
    SYST_CSR = 5u;
    for (k = 0; k < 16; ++k) {
        uint32_t t0 = SYST_CVR, t1 = SYST_CVR;
        best = ticks(t0, t1) < best ? ticks(t0, t1) : best;
    }
    overhead = best;
    for (i = 0; i < 4; ++i) {
        out.tau[i] = (ade_real)0.0;
    }
    if (ade_ctrl_default_config(ADE_LEFT, ADE_CTRL_COMPUTED_TORQUE, &cfg) != ADE_OK) {
        ++fails;
    }
    cfg.payload_kg = (ade_real)0.35;

    /* joint reference: the hold */
    (void)ade_ctrl_init(ADE_LEFT, &st);
    ref.kind = ADE_CTRL_REF_JOINT;
    for (i = 0; i < 4; ++i) {
        ref.q[i] = hold[i];
        ref.qd[i] = (ade_real)0.0;
        ref.qdd[i] = (ade_real)0.0;
    }
    for (k = 0; k < N_HOLD; ++k) {
        frame_at(hold);
        check_out(measured_step(&joint), ADE_OK);
    }

    /* Cartesian reference: a 20 cm minimum-jerk line, outwards and up (0, 1, 1)/sqrt(2), tracked */
    (void)ade_ctrl_init(ADE_LEFT, &st);
    (void)ade_where(ADE_LEFT, line_q0, T);
    p0[0] = T[3];
    p0[1] = T[7];
    p0[2] = T[11];
    ref.kind = ADE_CTRL_REF_CARTESIAN;
    frame_at(line_q0);
    for (k = 0; k < N_LINE; ++k) {
        const double s = (double)k / (double)(N_LINE - 1), u = 0.2 / sqrt(2.0);
        const double pos = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s), vel = 30.0 * s * s * (1.0 - s) * (1.0 - s) / 2.0;
        ref.p[0] = p0[0];
        ref.p[1] = (ade_real)((double)p0[1] + u * pos);
        ref.p[2] = (ade_real)((double)p0[2] + u * pos);
        ref.pd[0] = (ade_real)0.0;
        ref.pd[1] = (ade_real)(u * vel);
        ref.pd[2] = (ade_real)(u * vel);
        check_out(measured_step(&cart), ADE_OK);
        frame_at(out.q_ref);
    }

    /* a NaN sensor frame: the fault, then the latched hold on valid frames */
    in.position_rad[1] = (ade_real)NAN;
    check_out(measured_step(&fault), ADE_E_NONFINITE);
    for (k = 1; k < N_FAULT; ++k) {
        frame_at(out.q_ref);
        check_out(measured_step(&fault), ADE_E_NONFINITE);
    }

    printf("ICOUNT_OVERHEAD_TICKS %lu\n", (unsigned long)overhead);
    report(&joint);
    report(&cart);
    report(&fault);
    printf("STACK ade_ctrl_step %lu\n", (unsigned long)stack_max);
    printf("CTRL_FAILS %u\n", fails);
    return fails != 0u;
}
