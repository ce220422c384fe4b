#pragma once
// Sets a baud rate that has no Bxxx constant through Linux termios2 (BOTHER). Kept in its own
// file because <asm/termbits.h> cannot be included next to <termios.h>.

#include <cstdint>

namespace microsteer::coils {

// Returns 0 or an errno value.
int setLinuxCustomBaud(int fd, std::uint32_t baud);

}  // namespace microsteer::coils
