// GUIDs as BCF and IFC write them (shared/FORMATS.md, BCF): a BCF topic or viewpoint is named by a
// lower-case UUID "xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx"; an IFC element by its 22-character
// GlobalId, the same 128 bits in IFC's base-64 alphabet "0-9 A-Z a-z _ $" (the first character
// carries the top 2 bits, each of the other 21 six bits; buildingSMART's published vector is
// f70dd363-bfe3-495d-84a0-2c02dcb7d4d2 -> 3t3TDZl_D9NOIWB0BSjzJI).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "plumbline/util/result.hpp"

namespace plumbline {

struct Uuid {
  std::array<std::uint8_t, 16> bytes{};
  bool operator==(const Uuid&) const = default;
};

// "f70dd363-bfe3-495d-84a0-2c02dcb7d4d2" (lower case).
std::string UuidString(const Uuid& uuid);
// Accepts upper or lower case hex with the four dashes; an Error names what is wrong.
Result<Uuid> ParseUuid(std::string_view text);

// The 22-character IFC GlobalId of a UUID, and back.
std::string CompressGuid(const Uuid& uuid);
Result<Uuid> ExpandGlobalId(std::string_view global_id);
// True when `text` is 22 characters of IFC's alphabet with a first character 0-3.
bool IsIfcGlobalId(std::string_view text);

// A name-based UUID (RFC 9562 version 8, variant 10): the same name always gives the same UUID,
// so that a topic exported again for the same window keeps its GUID and a BIM tool updates it
// instead of adding a copy. Not a cryptographic hash: names are not secret.
Uuid NameUuid(std::string_view name);

}  // namespace plumbline
