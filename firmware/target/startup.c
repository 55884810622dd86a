// Reset handler and vector table of the Cortex-M4F test image (docs/firmware.md): enable the FPU
// (CP10/CP11 full access) before any floating-point instruction, copy .data, zero .bss, open the
// semihosting handles of newlib's librdimon, run the static constructors, call main, exit through
// semihosting with main's status.
#include <stdint.h>
#include <stdlib.h>

extern uint32_t __data_load, __data_start, __data_end, __bss_start__, __bss_end__, __stack_top;
extern void initialise_monitor_handles(void);
extern void __libc_init_array(void);
extern int main(void);

#define SCB_CPACR (*(volatile uint32_t*)0xE000ED88u)

void Reset_Handler(void) __attribute__((noreturn));
void Reset_Handler(void) {
  SCB_CPACR |= (0xFu << 20);  // CP10, CP11: full access (the FPU)
  __asm volatile("dsb\n\tisb" ::: "memory");
  for (uint32_t *src = &__data_load, *dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start__; dst < &__bss_end__;) *dst++ = 0;
  initialise_monitor_handles();
  __libc_init_array();
  exit(main());
}

// newlib's __libc_init_array calls _init (crti.o, not linked with -nostartfiles): nothing to do.
void _init(void) {}
void _fini(void) {}

static void Fault_Handler(void) {
  // A fault is a failed test: leave through semihosting with a distinct status.
  exit(99);
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&__stack_top),
    Reset_Handler,
    Fault_Handler,  // NMI
    Fault_Handler,  // HardFault
    Fault_Handler,  // MemManage
    Fault_Handler,  // BusFault
    Fault_Handler,  // UsageFault
    0, 0, 0, 0,
    Fault_Handler,  // SVCall
    Fault_Handler,  // DebugMon
    0,
    Fault_Handler,  // PendSV
    Fault_Handler,  // SysTick (never enabled as an interrupt)
};
