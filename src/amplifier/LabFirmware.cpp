#include "microsteer/amplifier/LabFirmware.h"

#include <algorithm>
#include <cmath>
#include <cstring>

// Line numbers: main_new = main_new_arduino.ino (MicroRoboScopeFinal, commit 1b318cd),
// main2 = main2.ino (Magnetoacoustic-Microrobotic-Manipulation-System, commit 3f44578).

namespace microsteer::amplifier {

namespace {

constexpr float kPi = 3.1415926535897932384626433832795f;  // both files' #define PI
constexpr std::size_t kCoil4 = 3;  // pins 10/9: Timer2, whose compare register is 8 bits

// Arduino's own macros, not std::max/std::clamp: they differ on NaN, and NaN does reach them
// (psi = 0 makes c = 1/tan(0) infinite, main_new lines 609-613).
float arduinoMax(float a, float b) {
    return a > b ? a : b;
}
float arduinoConstrain(float amt, float low, float high) {
    return amt < low ? low : (amt > high ? high : amt);
}

}  // namespace

double FirmwareCoilDrive::signedFraction() const {
    if (sign == 0 || pwm <= 0)
        return 0.0;
    double fraction = 1.0;  // 255 is a plain HIGH; above it a 16-bit timer never matches
    if (pwm < 255)
        fraction = pwm / 255.0;
    return sign * fraction;
}

LabFirmware::LabFirmware(LabFirmwareKind kind) : kind_(kind) {}

void LabFirmware::receive(std::span<const std::uint8_t> payload) {
    const std::size_t n = std::min(payload.size(), rx_buffer_.size());
    std::memcpy(rx_buffer_.data(), payload.data(), n);
}

float LabFirmware::action(std::size_t i) const {
    float v = 0.0f;
    if (i < actionCount())
        std::memcpy(&v, rx_buffer_.data() + 4 * i, sizeof v);  // AVR floats are little-endian
    return v;
}

// setN(DC): main_new lines 338-362 (constrain to [-1, 1], dirN, one H-bridge leg at
// trunc(|DC| * 255)); main2 lines 192-215 (the same without constrain and without dirN).
void LabFirmware::set(std::size_t coil, float duty) {
    if (kind_ == LabFirmwareKind::MainNewArduino)
        duty = arduinoConstrain(duty, -1.0f, 1.0f);
    FirmwareCoilDrive& c = coils_[coil];
    c.duty = duty;
    // analogWrite(pin, abs(DC)*255) takes an AVR int: truncation, and at most 32767 there.
    const float level = std::min(std::abs(duty) * 255.0f, 32767.0f);
    if (duty > 0) {
        c.dir = 1;
        c.sign = 1;
        c.pwm = static_cast<int>(level);
    } else if (duty < 0) {
        c.dir = -1;
        c.sign = -1;
        c.pwm = static_cast<int>(level);
    } else {  // zero, and NaN, which fails both comparisons
        c.dir = 1;
        c.sign = 0;
        c.pwm = 0;
    }
    if (coil == kCoil4 && c.pwm > 255)
        c.pwm &= 0xFF;  // OCR2A/OCR2B hold 8 bits
}

// The field both firmware compute before choosing coils: main_new lines 538-675, main2 lines
// 352-443 (main2 has no amplitude slot: its rolling field has amplitude 1, lines 388-390).
LabFirmware::Field LabFirmware::finalField(float t) const {
    const bool main_new = kind_ == LabFirmwareKind::MainNewArduino;
    const float amplitude = main_new ? action(0) : 1.0f;
    const std::size_t base = main_new ? 1 : 0;
    const Field uniform{action(base), action(base + 1), action(base + 2)};
    const float alpha = action(base + 3);
    const float gamma = action(base + 4);
    const float rolling_frequency = action(base + 5);
    const float psi = action(base + 6);
    const float equal_field_status = action(9);  // slot 9 in both

    const float omega = 2 * kPi * rolling_frequency;  // main_new line 582, main2 line 375
    Field roll{};
    if (omega != 0) {
        // main_new lines 601-603, main2 lines 388-390.
        roll.x = amplitude * (-(std::cos(alpha) * std::cos(gamma) * std::cos(omega * t)) +
                              (std::sin(alpha) * std::sin(omega * t)));
        roll.y = amplitude * (-(std::sin(alpha) * std::cos(gamma) * std::cos(omega * t)) -
                              (std::cos(alpha) * std::sin(omega * t)));
        roll.z = amplitude * (std::sin(gamma) * std::cos(omega * t));
        // The conical bias: main_new lines 609-621, main2 lines 394-405.
        float c = 0.0f;
        Field per{};
        if (psi < kPi / 2) {
            c = 1 / std::tan(psi);
            per.x = c * std::cos(alpha) * std::sin(gamma);
            per.y = std::tan(alpha) * per.x;
            per.z = per.x * (1 / std::cos(alpha)) * (1 / std::tan(gamma));
        }
        // main_new lines 627-629, main2 lines 408-410.
        roll.x = (roll.x + per.x) / (1 + c);
        roll.y = (roll.y + per.y) / (1 + c);
        roll.z = (roll.z + per.z) / (1 + c);
    }
    const Field b{uniform.x + roll.x, uniform.y + roll.y, uniform.z + roll.z};  // lines 636-638
    if (b.x == 0 && b.y == 0 && b.z == 0)  // main_new line 645, main2 line 421
        return Field{};
    // main_new lines 655-664, main2 lines 428-434.
    const float magnitude =
        arduinoMax(std::sqrt(uniform.x * uniform.x + uniform.y * uniform.y + uniform.z * uniform.z),
                   std::sqrt(roll.x * roll.x + roll.y * roll.y + roll.z * roll.z));
    const float denom = std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z);
    Field out{magnitude * (b.x / denom), magnitude * (b.y / denom), magnitude * (b.z / denom)};
    if (equal_field_status == 1) {  // main_new lines 670-674, main2 lines 436-440
        out.y = out.y * 0.6f;
        out.z = out.z * 0.3f;
    }
    return out;
}

void LabFirmware::loop(float t_s) {
    if (kind_ == LabFirmwareKind::MainNewArduino)
        loopMainNew(t_s);
    else
        loopMain2(t_s);
}

void LabFirmware::loopMainNew(float t_s) {
    const Field f = finalField(t_s);
    // Any coil slot nonzero: the coils are driven directly (lines 680-689).
    bool manual = false;
    for (std::size_t k = 0; k < 6; ++k)
        manual = manual || action(11 + k) != 0;
    if (manual) {
        for (std::size_t k = 0; k < 6; ++k)
            set(k, action(11 + k));
        return;
    }
    if (action(8) != 0) {  // gradient: one coil of each pair, lines 699-736
        const auto pairOf = [&](float b, std::size_t plus, std::size_t minus) {
            if (b > 0) {
                set(plus, b);
            } else if (b < 0) {
                set(minus, b);
            } else {
                set(plus, 0);
                set(minus, 0);
            }
        };
        pairOf(f.y, 0, 2);
        pairOf(f.x, 1, 3);
        pairOf(f.z, 4, 5);
        return;
    }
    // Uniform: opposing pairs with opposite duty signs, lines 745-750.
    set(0, f.y);
    set(1, f.x);
    set(2, -f.y);
    set(3, -f.x);
    set(4, f.z);
    set(5, -f.z);
}

void LabFirmware::loopMain2(float t_s) {
    const Field f = finalField(t_s);
    if (action(8) != 0) {  // gradient, lines 447-484: its Y pair is the other way round
        if (f.y < 0) {
            set(0, f.y);
        } else if (f.y > 0) {
            set(2, f.y);
        } else {
            set(0, 0);
            set(2, 0);
        }
        const auto pairOf = [&](float b, std::size_t plus, std::size_t minus) {
            if (b > 0) {
                set(plus, b);
            } else if (b < 0) {
                set(minus, b);
            } else {
                set(plus, 0);
                set(minus, 0);
            }
        };
        pairOf(f.x, 1, 3);
        pairOf(f.z, 4, 5);
        return;
    }
    set(0, f.y);  // lines 488-493
    set(1, f.x);
    set(2, -f.y);
    set(3, -f.x);
    set(4, f.z);
    set(5, -f.z);
}

float LabFirmware::reportedCurrent_A(std::size_t coil, double current_A, double noise_V) const {
    // The sensor reads the magnitude; dirN gives it the sign of the last duty (lines 771-776).
    const double volts = 2.52 + 0.185 * std::abs(current_A) + noise_V;
    const double raw = std::clamp(std::round(volts * 1023.0 / 4.93), 0.0, 1023.0);
    const float voltage = static_cast<float>(raw) * 4.93f / 1023.0f;  // line 135
    const float current = (voltage - 2.52f) / 0.185f;                 // line 136
    return current * static_cast<float>(coils_[coil].dir);
}

}  // namespace microsteer::amplifier
