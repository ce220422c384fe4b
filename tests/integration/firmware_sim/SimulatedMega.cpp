#include "SimulatedMega.h"

#include <cstdlib>

extern "C" {
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
}

namespace microsteer::testing {

namespace {
constexpr std::uint32_t kClock_Hz = 16000000;
}

std::unique_ptr<SimulatedMega> SimulatedMega::load(const std::string& elf_path,
                                                   std::string& error) {
    std::unique_ptr<SimulatedMega> m(new SimulatedMega());
    m->firmware_ = std::make_unique<elf_firmware_t>();
    if (elf_read_firmware(elf_path.c_str(), m->firmware_.get()) != 0) {
        error = "simavr cannot read " + elf_path;
        return nullptr;
    }
    m->avr_ = avr_make_mcu_by_name("atmega2560");
    if (m->avr_ == nullptr) {
        error = "simavr has no atmega2560";
        return nullptr;
    }
    avr_init(m->avr_);
    m->avr_->frequency = kClock_Hz;
    m->avr_->log = 0;
    avr_load_firmware(m->avr_, m->firmware_.get());

    std::uint32_t flags = 0;
    avr_ioctl(m->avr_, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
    flags &= ~static_cast<std::uint32_t>(AVR_UART_FLAG_STDIO);  // bytes, not console lines
    avr_ioctl(m->avr_, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    const auto irq = [&](int which) {
        return avr_io_getirq(m->avr_, AVR_IOCTL_UART_GETIRQ('0'), which);
    };
    m->uart_in_ = irq(UART_IRQ_INPUT);
    avr_irq_register_notify(irq(UART_IRQ_OUTPUT), &SimulatedMega::onOutput, m.get());
    avr_irq_register_notify(irq(UART_IRQ_OUT_XON), &SimulatedMega::onXon, m.get());
    avr_irq_register_notify(irq(UART_IRQ_OUT_XOFF), &SimulatedMega::onXoff, m.get());
    return m;
}

SimulatedMega::~SimulatedMega() {
    if (avr_ != nullptr)
        avr_terminate(avr_);
    if (firmware_) {
        // simavr has no function that frees what elf_read_firmware allocated.
        for (std::uint32_t i = 0; i < firmware_->symbolcount; ++i)
            std::free(firmware_->symbol[i]);
        std::free(firmware_->symbol);
        std::free(firmware_->flash);
        std::free(firmware_->eeprom);
        std::free(firmware_->fuse);
        std::free(firmware_->lockbits);
    }
}

void SimulatedMega::onOutput(avr_irq_t*, std::uint32_t value, void* self) {
    static_cast<SimulatedMega*>(self)->received_.push_back(static_cast<std::uint8_t>(value));
}

void SimulatedMega::onXon(avr_irq_t*, std::uint32_t, void* self) {
    static_cast<SimulatedMega*>(self)->uart_full_ = false;
}

void SimulatedMega::onXoff(avr_irq_t*, std::uint32_t, void* self) {
    static_cast<SimulatedMega*>(self)->uart_full_ = true;
}

void SimulatedMega::runFor(std::chrono::microseconds duration) {
    const std::uint64_t end =
        avr_->cycle + static_cast<std::uint64_t>(duration.count()) * (kClock_Hz / 1000000);
    while (avr_->cycle < end) {
        if (!pending_.empty() && !uart_full_) {
            avr_raise_irq(uart_in_, pending_.front());
            pending_.pop_front();
        }
        avr_run(avr_);
    }
}

std::chrono::microseconds SimulatedMega::now() const {
    return std::chrono::microseconds(avr_->cycle / (kClock_Hz / 1000000));
}

void SimulatedMega::send(std::span<const std::uint8_t> bytes) {
    pending_.insert(pending_.end(), bytes.begin(), bytes.end());
}

std::vector<std::uint8_t> SimulatedMega::takeReceived() {
    std::vector<std::uint8_t> out;
    out.swap(received_);
    return out;
}

std::uint8_t SimulatedMega::data(std::uint16_t address) const {
    return avr_->data[address];
}

void SimulatedMega::hang() {
    hang_pc_ = avr_->pc;
    hang_saved_[0] = avr_->flash[hang_pc_];
    hang_saved_[1] = avr_->flash[hang_pc_ + 1];
    avr_->flash[hang_pc_] = 0xFF;  // rjmp .-2 (0xCFFF): jump to itself
    avr_->flash[hang_pc_ + 1] = 0xCF;
    hung_ = true;
}

void SimulatedMega::unhang() {
    if (!hung_)
        return;
    avr_->flash[hang_pc_] = hang_saved_[0];
    avr_->flash[hang_pc_ + 1] = hang_saved_[1];
    hung_ = false;
}

}  // namespace microsteer::testing
