/* Startup code for the QEMU mps2-an386 test firmware (Cortex-M4F, bare metal, newlib + semihosting).
 *
 * Reset_Handler: enable the FPU (CPACR CP10/CP11 full access) before any floating-point instruction,
 * copy .data, zero .bss, run static constructors, initialise newlib's semihosting I/O (rdimon), call
 * main() and exit with its return value; newlib's exit() ends in SYS_EXIT_EXTENDED, which QEMU turns
 * into its own process exit status. Faults print a message over semihosting and exit with status 99.
 * Compiled without floating point in the reset path (-mgeneral-regs-only is not needed: the code
 * below uses only integer registers until the FPU is on).
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

extern uint32_t __etext, __data_start__, __data_end__, __bss_start__, __bss_end__, __StackTop;
extern int main(void);
extern void initialise_monitor_handles(void);
extern void __libc_init_array(void);

void Reset_Handler(void);
void Fault_Handler(void);
void Default_Handler(void);
void _init(void);
void _fini(void);

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_CFSR (*(volatile uint32_t *)0xE000ED28u)
#define SCB_HFSR (*(volatile uint32_t *)0xE000ED2Cu)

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
    Default_Handler, /* SysTick */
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
    __libc_init_array();
    initialise_monitor_handles();
    exit(main());
}

/* crti/crtn are not linked (-nostartfiles): newlib's __libc_init_array/__libc_fini_array call these. */
void _init(void) {}
void _fini(void) {}

void Fault_Handler(void)
{
    printf("FAULT: CFSR=0x%08lx HFSR=0x%08lx\n", (unsigned long)SCB_CFSR, (unsigned long)SCB_HFSR);
    exit(99);
}

void Default_Handler(void)
{
    printf("FAULT: unexpected exception\n");
    exit(98);
}
