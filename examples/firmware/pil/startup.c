/* Startup of the PIL firmware image on QEMU's mps2-an386 (Cortex-M4F, bare metal, no stdio).
 *
 * Reset_Handler: enable the FPU (CPACR CP10/CP11) before any floating-point instruction, copy .data,
 * zero .bss, call main(). main() never returns on a board; here it returns when the host ends the
 * session, and the image stops the emulator through semihosting (SYS_EXIT, QEMU -semihosting).
 * A fault stops it with a non-zero exit status (QEMU reports an exit reason other than
 * ApplicationExit as status 1). Built without floating point in this file's reset path.
 */
#include <stdint.h>

extern uint32_t __etext, __data_start__, __data_end__, __bss_start__, __bss_end__, __StackTop;
extern int main(void);

void Reset_Handler(void);
void Fault_Handler(void);
void pil_exit(int code);

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SEMIHOST_SYS_EXIT 0x18u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUNTIME_ERROR 0x20023u

__attribute__((section(".isr_vector"), used)) void (*const vector_table[16])(void) = {
    (void (*)(void))(uintptr_t)&__StackTop, /* initial main stack pointer */
    Reset_Handler,
    Fault_Handler, /* NMI */
    Fault_Handler, /* HardFault */
    Fault_Handler, /* MemManage */
    Fault_Handler, /* BusFault */
    Fault_Handler, /* UsageFault */
    0, 0, 0, 0,
    Fault_Handler, /* SVCall */
    Fault_Handler, /* DebugMonitor */
    0,
    Fault_Handler, /* PendSV */
    Fault_Handler, /* SysTick: never enabled as an interrupt (polled) */
};

/* Semihosting SYS_EXIT: code 0 = ApplicationExit (QEMU exits 0), anything else = RunTimeError (1). */
__attribute__((noreturn)) void pil_exit(int code)
{
    register uint32_t r0 __asm("r0") = SEMIHOST_SYS_EXIT;
    register uint32_t r1 __asm("r1") = code == 0 ? ADP_STOPPED_APPLICATION_EXIT : ADP_STOPPED_RUNTIME_ERROR;
    __asm volatile("bkpt 0xab" : : "r"(r0), "r"(r1) : "memory");
    for (;;) {
    }
}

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
    pil_exit(main());
}

void Fault_Handler(void)
{
    pil_exit(99);
}
