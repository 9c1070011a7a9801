/* Startup code of every firmware image of the project on QEMU's mps2-an386 board (Cortex-M4F, bare
 * metal): the test firmware (tests/firmware, newlib + semihosting I/O) and, compiled with
 * -DSTARTUP_NO_STDIO, the firmware in the loop (examples/firmware/pil: no stdio, derive.sim.pil).
 *
 * Reset_Handler: enable the FPU (CPACR CP10/CP11 full access) before any floating-point instruction,
 * copy .data, zero .bss, then
 *   - by default: run static constructors, initialise newlib's semihosting I/O (rdimon), call main()
 *     and exit with its return value; newlib's exit() ends in SYS_EXIT_EXTENDED, which QEMU turns into
 *     its own process exit status. Faults print a message over semihosting and exit with status 99
 *     (98: an unexpected exception);
 *   - STARTUP_NO_STDIO: call main() (on a board it never returns; the PIL image returns when the host
 *     ends the session) and stop the emulator through semihosting SYS_EXIT (QEMU -semihosting): code 0
 *     is ApplicationExit (QEMU exits 0), anything else RunTimeError (QEMU exits 1). Faults exit that way
 *     too, without printing (no stdio is linked).
 * Compiled without floating point in the reset path (-mgeneral-regs-only is not needed: the code
 * below uses only integer registers until the FPU is on).
 */
#include <stdint.h>
#ifndef STARTUP_NO_STDIO
#include <stdio.h>
#include <stdlib.h>
#endif

extern uint32_t __etext, __data_start__, __data_end__, __bss_start__, __bss_end__, __StackTop;
extern int main(void);

void Reset_Handler(void);
void Fault_Handler(void);
void Default_Handler(void);

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_CFSR (*(volatile uint32_t *)0xE000ED28u)
#define SCB_HFSR (*(volatile uint32_t *)0xE000ED2Cu)
#define EXIT_FAULT 99
#define EXIT_UNEXPECTED 98

#ifdef STARTUP_NO_STDIO
#define SEMIHOST_SYS_EXIT 0x18u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUNTIME_ERROR 0x20023u

/* Semihosting SYS_EXIT: code 0 = ApplicationExit (QEMU exits 0), anything else = RunTimeError (1). */
__attribute__((noreturn)) static void board_exit(int code)
{
    register uint32_t r0 __asm("r0") = SEMIHOST_SYS_EXIT;
    register uint32_t r1 __asm("r1") = code == 0 ? ADP_STOPPED_APPLICATION_EXIT : ADP_STOPPED_RUNTIME_ERROR;
    __asm volatile("bkpt 0xab" : : "r"(r0), "r"(r1) : "memory");
    for (;;) {
    }
}
#else
extern void initialise_monitor_handles(void);
extern void __libc_init_array(void);
void _init(void);
void _fini(void);
#endif

__attribute__((section(".isr_vector"), used)) void (*const vector_table[16])(void) = {
    (void (*)(void))(uintptr_t)&__StackTop, /* initial main stack pointer */
    Reset_Handler,   /* reset */
    Default_Handler, /* NMI */
    Fault_Handler,   /* HardFault */
    Fault_Handler,   /* MemManage */
    Fault_Handler,   /* BusFault */
    Fault_Handler,   /* UsageFault */
    0, 0, 0, 0,      /* reserved */
    Default_Handler, /* SVCall */
    Default_Handler, /* DebugMonitor */
    0,               /* reserved */
    Default_Handler, /* PendSV */
    Default_Handler, /* SysTick: never enabled as an interrupt (polled) */
};

__attribute__((noreturn)) void Reset_Handler(void)
{
    SCB_CPACR |= (0xFu << 20); /* CP10, CP11: full access (FPv4-SP) */
    __asm volatile("dsb\n\tisb" ::: "memory");

    const uint32_t *src = &__etext;
    for (uint32_t *dst = &__data_start__; dst < &__data_end__;) {
        *dst++ = *src++;
    }
    for (uint32_t *dst = &__bss_start__; dst < &__bss_end__;) {
        *dst++ = 0u;
    }
#ifdef STARTUP_NO_STDIO
    board_exit(main());
#else
    __libc_init_array();
    initialise_monitor_handles();
    exit(main());
#endif
}

#ifdef STARTUP_NO_STDIO
void Fault_Handler(void)
{
    board_exit(EXIT_FAULT);
}

void Default_Handler(void)
{
    board_exit(EXIT_UNEXPECTED);
}
#else
/* crti/crtn are not linked (-nostartfiles): newlib's __libc_init_array/__libc_fini_array call these. */
void _init(void) {}
void _fini(void) {}

void Fault_Handler(void)
{
    printf("FAULT: CFSR=0x%08lx HFSR=0x%08lx\n", (unsigned long)SCB_CFSR, (unsigned long)SCB_HFSR);
    exit(EXIT_FAULT);
}

void Default_Handler(void)
{
    printf("FAULT: unexpected exception\n");
    exit(EXIT_UNEXPECTED);
}
#endif
