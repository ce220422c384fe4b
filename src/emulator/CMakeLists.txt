# microsteer-amp-emulator: wraps the amplifier logic around a pseudo-terminal.
# (filled by the coil-driver work)
