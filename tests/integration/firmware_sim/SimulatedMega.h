#pragma once
// The firmware's own .elf (scripts/build-firmware.sh) running on simavr's ATmega2560 at
// 16 MHz: its UART as a byte stream, its registers readable, time counted in the simulated
// CPU's cycles, so tests are exact and independent of the host's speed.

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <string>
#include <vector>

struct avr_t;
struct avr_irq_t;
struct elf_firmware_t;

namespace microsteer::testing {

class SimulatedMega {
  public:
    // Loads the firmware; an empty pointer and `error` set when simavr cannot.
    static std::unique_ptr<SimulatedMega> load(const std::string& elf_path, std::string& error);
    ~SimulatedMega();
    SimulatedMega(const SimulatedMega&) = delete;
    SimulatedMega& operator=(const SimulatedMega&) = delete;

    // Runs the CPU for `duration` of simulated time, feeding queued bytes to the UART as fast
    // as its receive FIFO takes them.
    void runFor(std::chrono::microseconds duration);
    std::chrono::microseconds now() const;

    void send(std::span<const std::uint8_t> bytes);
    std::vector<std::uint8_t> takeReceived();

    // A byte of the data space (registers at their ATmega2560 data addresses).
    std::uint8_t data(std::uint16_t address) const;

    // A hung MCU: the instruction at the program counter becomes a jump to itself.
    void hang();
    // Puts the original instruction back (the firmware runs again after its next reset).
    void unhang();

  private:
    SimulatedMega() = default;
    static void onOutput(avr_irq_t* irq, std::uint32_t value, void* self);
    static void onXon(avr_irq_t* irq, std::uint32_t value, void* self);
    static void onXoff(avr_irq_t* irq, std::uint32_t value, void* self);

    std::unique_ptr<elf_firmware_t> firmware_;  // what simavr read from the .elf, freed last
    avr_t* avr_{nullptr};
    avr_irq_t* uart_in_{nullptr};
    bool uart_full_{false};
    std::deque<std::uint8_t> pending_;
    std::vector<std::uint8_t> received_;
    std::uint32_t hang_pc_{0};
    std::uint8_t hang_saved_[2]{};
    bool hung_{false};
};

}  // namespace microsteer::testing
