// SHA-256 (FIPS PUB 180-4, sections 4.1.2, 5.1.1, 6.2) of a byte string, as lower-case hex: the checksum the result
// file records for the gravity-field coefficient file it was computed with (gravity_field.hpp). Own implementation,
// tested against the NIST example vectors and `sha256sum` (tests/kernels/forces/test_gravity_field.cpp).
#pragma once

#include <string>
#include <string_view>

namespace relmc {

// 64 lower-case hex digits of SHA-256(bytes).
[[nodiscard]] std::string sha256_hex(std::string_view bytes);

} // namespace relmc
