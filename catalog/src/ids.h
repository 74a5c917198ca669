// Identifiers and timestamps for stored records.
#pragma once

#include <string>

namespace fabric::catalog {

std::string NowUtc();                   // "2026-12-13T06:40:18.123Z"
std::string RandomHex(int bytes);       // from std::random_device, for ids (not secrets)
std::string Slugify(const std::string& text);  // "Wool Tropical (B)" -> "wool-tropical-b"

}  // namespace fabric::catalog
