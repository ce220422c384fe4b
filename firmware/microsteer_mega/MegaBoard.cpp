#include "MegaBoard.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>

#include "BoardConfig.h"

namespace microsteer {
namespace firmware {

namespace {

// What the interrupt handlers share with the main loop. An ISR can reach nothing but a
// file-scope object, so this is the firmware's one piece of static state; nothing outside this
// file sees it. Ring indices are uint8_t so they wrap at the 256-byte size by themselves.
struct InterruptShared {
    volatile uint64_t timer0_overflows;
    volatile uint8_t rx[256];
    volatile uint8_t rx_head;  // written by the RX interrupt
    volatile uint8_t rx_tail;  // written by the main loop
    volatile uint32_t rx_overruns;
    volatile uint8_t tx[256];
    volatile uint8_t tx_head;  // written by the main loop
    volatile uint8_t tx_tail;  // written by the UDRE interrupt
};
InterruptShared shared;

constexpr uint8_t kPwmPinsB = _BV(PB4) | _BV(PB5) | _BV(PB6);             // D10 D11 D12
constexpr uint8_t kPwmPinsE = _BV(PE4) | _BV(PE5);                        // D2 D3
constexpr uint8_t kPwmPinsH = _BV(PH3) | _BV(PH4) | _BV(PH5) | _BV(PH6);  // D6 D7 D8 D9
constexpr uint8_t kPwmPinsL = _BV(PL3) | _BV(PL4) | _BV(PL5);             // D46 D45 D44
constexpr uint8_t kEnablePinsA = 0xFF;  // D22..D29: EN of lab coils 3, 2, 1, 6
constexpr uint8_t kEnablePinsC = 0xF0;  // D33 D32 D31 D30 (PC4..PC7): EN of lab coils 4, 5

}  // namespace

ISR(TIMER0_OVF_vect) {
    shared.timer0_overflows = shared.timer0_overflows + 1;
}

ISR(USART0_RX_vect) {
    const uint8_t byte = UDR0;
    const uint8_t next = static_cast<uint8_t>(shared.rx_head + 1);
    if (next == shared.rx_tail) {
        shared.rx_overruns = shared.rx_overruns + 1;
        return;
    }
    shared.rx[shared.rx_head] = byte;
    shared.rx_head = next;
}

ISR(USART0_UDRE_vect) {
    if (shared.tx_tail == shared.tx_head) {
        UCSR0B &= static_cast<uint8_t>(~_BV(UDRIE0));  // nothing left: stop asking
        return;
    }
    UDR0 = shared.tx[shared.tx_tail];
    shared.tx_tail = static_cast<uint8_t>(shared.tx_tail + 1);
}

MegaBoard::MegaBoard() {
    // After a watchdog reset the watchdog stays on: clear its flag and stop it first, or the
    // board would reset again while setting up.
    MCUSR = 0;
    wdt_disable();
    setupOutputs();
    setupPwm();
    setupClock();
    setupUart();
    setupAdc();
    sei();
    wdt_enable(WDTO_120MS);
}

void MegaBoard::setupOutputs() {
    PORTA &= static_cast<uint8_t>(~kEnablePinsA);
    PORTC &= static_cast<uint8_t>(~kEnablePinsC);
    PORTB &= static_cast<uint8_t>(~kPwmPinsB);
    PORTE &= static_cast<uint8_t>(~kPwmPinsE);
    PORTH &= static_cast<uint8_t>(~kPwmPinsH);
    PORTL &= static_cast<uint8_t>(~kPwmPinsL);
    DDRA |= kEnablePinsA;
    DDRC |= kEnablePinsC;
    DDRB |= kPwmPinsB;
    DDRE |= kPwmPinsE;
    DDRH |= kPwmPinsH;
    DDRL |= kPwmPinsL;
}

// 8-bit phase-correct PWM (WGMn0), non-inverting on the channels in use, prescaler 1:
// 16 MHz / 510 = 31.4 kHz. A compare value of 0 holds the pin low, 255 holds it high.
void MegaBoard::setupPwm() {
    OCR1A = 0;
    OCR1B = 0;
    OCR2A = 0;
    OCR2B = 0;
    OCR3B = 0;
    OCR3C = 0;
    OCR4A = 0;
    OCR4B = 0;
    OCR4C = 0;
    OCR5A = 0;
    OCR5B = 0;
    OCR5C = 0;
    TCCR1A = _BV(COM1A1) | _BV(COM1B1) | _BV(WGM10);
    TCCR1B = _BV(CS10);
    TCCR2A = _BV(COM2A1) | _BV(COM2B1) | _BV(WGM20);
    TCCR2B = _BV(CS20);
    TCCR3A = _BV(COM3B1) | _BV(COM3C1) | _BV(WGM30);
    TCCR3B = _BV(CS30);
    TCCR4A = _BV(COM4A1) | _BV(COM4B1) | _BV(COM4C1) | _BV(WGM40);
    TCCR4B = _BV(CS40);
    TCCR5A = _BV(COM5A1) | _BV(COM5B1) | _BV(COM5C1) | _BV(WGM50);
    TCCR5B = _BV(CS50);
}

// Timer 0, normal mode, prescaler 64: 250 kHz, an overflow every 1.024 ms.
void MegaBoard::setupClock() {
    TCCR0A = 0;
    TCCR0B = _BV(CS01) | _BV(CS00);
    TIMSK0 = _BV(TOIE0);
}

// 8N1 with double speed: UBRR = 16 MHz / (8 * baud) - 1, which is exactly 3 at 500000 baud.
void MegaBoard::setupUart() {
    constexpr uint32_t ubrr = F_CPU / (8UL * kBaud) - 1;
    static_assert(F_CPU % (8UL * kBaud) == 0, "the baud must be exact at this clock");
    UBRR0 = static_cast<uint16_t>(ubrr);
    UCSR0A = _BV(U2X0);
    UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
    UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
}

// AVcc reference (analogRead's default, which the lab measured as 4.93 V), ADC clock
// 16 MHz / 128 = 125 kHz: 104 µs a conversion. A0..A5 are digital-input-disabled.
void MegaBoard::setupAdc() {
    DIDR0 = 0x3F;
    ADMUX = _BV(REFS0);
    ADCSRB = 0;
    ADCSRA = _BV(ADEN) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);
    ADCSRA |= _BV(ADSC);  // the first conversion, on A0
}

int64_t MegaBoard::now_us() const {
    const uint8_t sreg = SREG;
    cli();
    uint64_t overflows = shared.timer0_overflows;
    const uint8_t count = TCNT0;
    if ((TIFR0 & _BV(TOV0)) != 0 && count < 255)
        ++overflows;  // it wrapped after cli(): the interrupt has not counted it yet
    SREG = sreg;
    return static_cast<int64_t>((overflows * 256u + count) * 4u);
}

bool MegaBoard::readByte(uint8_t& byte) {
    const uint8_t tail = shared.rx_tail;
    if (tail == shared.rx_head)
        return false;
    byte = shared.rx[tail];
    shared.rx_tail = static_cast<uint8_t>(tail + 1);
    return true;
}

void MegaBoard::write(const uint8_t* bytes, size_t count) {
    for (size_t i = 0; i < count; ++i) {
        const uint8_t next = static_cast<uint8_t>(shared.tx_head + 1);
        while (next == shared.tx_tail) {
            // Full: 255 bytes take 5 ms at 500000 baud, well inside the hardware watchdog.
        }
        shared.tx[shared.tx_head] = bytes[i];
        shared.tx_head = next;
        const uint8_t sreg = SREG;
        cli();
        UCSR0B |= _BV(UDRIE0);
        SREG = sreg;
    }
}

uint32_t MegaBoard::rxOverruns() const {
    const uint8_t sreg = SREG;
    cli();
    const uint32_t n = shared.rx_overruns;
    SREG = sreg;
    return n;
}

void MegaBoard::setBridge(uint8_t lab_coil, const amplifier::portable::HBridgeDrive& drive) {
    const uint8_t r = drive.pwm_r;
    const uint8_t l = drive.pwm_l;
    switch (lab_coil) {
        case 1:  // +Y: D2, D3
            OCR3B = r;
            OCR3C = l;
            return;
        case 2:  // +X: D44, D45
            OCR5C = r;
            OCR5B = l;
            return;
        case 3:  // -Y: D6, D7
            OCR4A = r;
            OCR4B = l;
            return;
        case 4:  // -X: D10, D9
            OCR2A = r;
            OCR2B = l;
            return;
        case 5:  // +Z: D12, D11
            OCR1B = r;
            OCR1A = l;
            return;
        case 6:  // -Z: D8, D46
            OCR4C = r;
            OCR5A = l;
            return;
        default:
            return;
    }
}

void MegaBoard::enableBridges(bool on) {
    if (on) {
        PORTA |= kEnablePinsA;
        PORTC |= kEnablePinsC;
    } else {
        PORTA &= static_cast<uint8_t>(~kEnablePinsA);
        PORTC &= static_cast<uint8_t>(~kEnablePinsC);
    }
}

void MegaBoard::pollCurrentSensors() {
    if ((ADCSRA & _BV(ADSC)) != 0)
        return;  // converting
    adc_accumulator_ += ADC;
    if (++adc_count_ == kSensorSamples) {
        sensor_sum_[adc_coil_] = adc_accumulator_;
        adc_accumulator_ = 0;
        adc_count_ = 0;
        adc_coil_ = static_cast<uint8_t>((adc_coil_ + 1) % 6);
        ADMUX = static_cast<uint8_t>(_BV(REFS0) | adc_coil_);  // lab coil n on A(n-1)
    }
    ADCSRA |= _BV(ADSC);
}

uint32_t MegaBoard::sensorSum(uint8_t lab_coil) const {
    return lab_coil >= 1 && lab_coil <= 6 ? sensor_sum_[lab_coil - 1] : 0;
}

void MegaBoard::kickHardwareWatchdog() {
    wdt_reset();
}

}  // namespace firmware
}  // namespace microsteer
