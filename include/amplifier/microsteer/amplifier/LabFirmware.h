#pragma once
// The lab's Arduino firmware, ported line by line, so the emulator does with the slots what the
// real board does: MaxSokolich/MicroRoboScopeFinal Arduino/main_new_arduino/main_new_arduino.ino
// ("main_new") and MaxSokolich/Magnetoacoustic-Microrobotic-Manipulation-System
// arduino/main2/main2.ino ("main2"). Line numbers in LabFirmware.cpp cite those files. Floats as
// on the AVR (double is float there). Portable: no OS calls.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace microsteer::amplifier {

enum class LabFirmwareKind { MainNewArduino, Main2 };

// One coil's H-bridge as set1..set6 leave it.
struct FirmwareCoilDrive {
    float duty{0.0f};  // what setN received (main_new: after constrain to [-1, 1])
    int pwm{0};        // analogWrite value on the active leg: trunc(|duty| * 255)
    int sign{0};       // +1 PWMR leg, -1 PWML leg, 0 both legs off
    int dir{0};        // the firmware's dirN (main_new): the sign it gives the ACS712 reading
    // The fraction of the supply the coil sees, signed (what the Arduino core's analogWrite
    // makes of `pwm` on this coil's timer: 0 and 255 are plain LOW and HIGH; main2 can ask for
    // more than 255, which a 16-bit timer in 8-bit mode holds HIGH and Timer2 wraps).
    double signedFraction() const;
};

class LabFirmware {
  public:
    static constexpr std::size_t kRxBufferSize = 254;  // SerialTransfer's MAX_PACKET_SIZE

    explicit LabFirmware(LabFirmwareKind kind);

    // One good packet's unstuffed payload, as myTransfer.rxObj(action) takes it: it copies
    // sizeof(action) bytes from the library's receive buffer, whose bytes beyond this packet's
    // length are left from earlier packets (main_new lines 527-532, main2 lines 342-346).
    void receive(std::span<const std::uint8_t> payload);
    // One pass of loop() at t_s = micros() / 1e6, updating the six coils' drives.
    void loop(float t_s);

    LabFirmwareKind kind() const { return kind_; }
    std::size_t actionCount() const { return kind_ == LabFirmwareKind::MainNewArduino ? 17 : 10; }
    float action(std::size_t i) const;
    // Coil1..coil6 in the firmware's order (+Y, +X, -Y, -X, +Z, -Z).
    const std::array<FirmwareCoilDrive, 6>& coils() const { return coils_; }
    // The ACS712 reading readCurrentFast() returns for a coil carrying |current_A|, times
    // dirN (main_new lines 126-137 and 771-776): 10-bit ADC at 4.93 V, 2.52 V offset,
    // 185 mV/A, `noise_V` added before the converter.
    float reportedCurrent_A(std::size_t coil, double current_A, double noise_V) const;

  private:
    struct Field {
        float x{0.0f}, y{0.0f}, z{0.0f};
    };
    void set(std::size_t coil, float duty);
    Field finalField(float t_s) const;
    void loopMainNew(float t_s);
    void loopMain2(float t_s);

    LabFirmwareKind kind_;
    std::array<std::uint8_t, kRxBufferSize> rx_buffer_{};
    std::array<FirmwareCoilDrive, 6> coils_{};
};

}  // namespace microsteer::amplifier
