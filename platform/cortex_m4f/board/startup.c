/* Reset and vector table of the Cortex-M4F board (ARMv7-M Architecture Reference Manual B1.5: the vector
   table holds the initial stack pointer then the handlers; CPACR at 0xE000ED88 gates the FPU, B3.2.20). */
#include <stdint.h>

extern uint32_t __StackTop;
extern uint32_t __data_start__, __data_end__, __data_load__;
extern uint32_t __bss_start__, __bss_end__;

extern void __libc_init_array(void);
extern int main(void);

void Reset_Handler(void);
void Default_Handler(void);
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));
void HardFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
/* The MPS2 AN386's UART interrupts (docs/firmware.md, "UARTs"): RX and TX of UART0-2 are external
   interrupts 0-5, vectors 16-21. */
void Uart0Rx_Handler(void) __attribute__((weak, alias("Default_Handler")));
void Uart0Tx_Handler(void) __attribute__((weak, alias("Default_Handler")));
void Uart1Rx_Handler(void) __attribute__((weak, alias("Default_Handler")));
void Uart1Tx_Handler(void) __attribute__((weak, alias("Default_Handler")));
void Uart2Rx_Handler(void) __attribute__((weak, alias("Default_Handler")));
void Uart2Tx_Handler(void) __attribute__((weak, alias("Default_Handler")));

/* Hooks an image may override: early init (the self-test opens semihosting there) and what happens when
   main returns (the firmware never returns; the self-test exits with main's code). */
__attribute__((weak)) void irbnavBoardEarlyInit(void) {}
__attribute__((weak)) void irbnavBoardExit(int code) {
  (void)code;
  for (;;) {
  }
}

/* -nostartfiles: crti/crtn are not linked, so __libc_init_array's _init and _fini are provided here. */
void _init(void) {}
void _fini(void) {}

/* ARMv7-M vector table: word 0 is the initial main stack pointer, words 1-15 the system handlers, then
   the external interrupts (the first 32 here; the others stay unused and disabled). */
typedef void (*Handler)(void);
struct VectorTable {
  uint32_t* initial_sp;
  Handler handlers[15];
  Handler irqs[32];
};

__attribute__((section(".isr_vector"), used)) static const struct VectorTable kVectors = {
    &__StackTop,
    {
        Reset_Handler,
        Default_Handler,   /* NMI */
        HardFault_Handler, /* HardFault */
        Default_Handler,   /* MemManage */
        Default_Handler,   /* BusFault */
        Default_Handler,   /* UsageFault */
        0, 0, 0, 0,
        Default_Handler,   /* SVCall */
        Default_Handler,   /* DebugMonitor */
        0,
        Default_Handler,   /* PendSV */
        SysTick_Handler,
    },
    {
        Uart0Rx_Handler, Uart0Tx_Handler, Uart1Rx_Handler, Uart1Tx_Handler, Uart2Rx_Handler, Uart2Tx_Handler,
        Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
        Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
        Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
        Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
        Default_Handler, Default_Handler,
    },
};

void Reset_Handler(void) {
  /* Full access to coprocessors 10 and 11 (the FPU) before any floating-point instruction. */
  *(volatile uint32_t*)0xE000ED88u |= (0xFu << 20);
  __asm volatile("dsb\n\tisb" ::: "memory");
  uint32_t* src = &__data_load__;
  for (uint32_t* dst = &__data_start__; dst < &__data_end__;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start__; dst < &__bss_end__;) *dst++ = 0u;
  irbnavBoardEarlyInit();
  __libc_init_array();
  irbnavBoardExit(main());
  for (;;) {
  }
}

void Default_Handler(void) {
  for (;;) {
  }
}
