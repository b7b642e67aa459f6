#include "plumbline/bcf/ifc_guid.hpp"

#include <cstdio>

namespace plumbline {
namespace {

constexpr char kIfcAlphabet[] = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";

int IfcDigit(char c) {
  for (int i = 0; i < 64; ++i)
    if (kIfcAlphabet[i] == c) return i;
  return -1;
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// 64-bit FNV-1a of `name` after a seed byte, then splitmix64's finaliser to spread the bits.
std::uint64_t NameHash(std::string_view name, std::uint8_t seed) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint8_t byte) {
    h ^= byte;
    h *= 1099511628211ull;
  };
  mix(seed);
  for (const char c : name) mix(static_cast<std::uint8_t>(c));
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  h ^= h >> 31;
  return h;
}

}  // namespace

std::string UuidString(const Uuid& uuid) {
  std::string out;
  char hex[3];
  for (int i = 0; i < 16; ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) out += '-';
    std::snprintf(hex, sizeof hex, "%02x", uuid.bytes[i]);
    out += hex;
  }
  return out;
}

Result<Uuid> ParseUuid(std::string_view text) {
  auto bad = [&text](const std::string& why) {
    return Error{"'" + std::string(text) + "' is not a UUID (" + why + ")"};
  };
  if (text.size() != 36) return bad("36 characters expected");
  Uuid uuid;
  int nibble = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i == 8 || i == 13 || i == 18 || i == 23) {
      if (text[i] != '-') return bad("a dash expected at character " + std::to_string(i + 1));
      continue;
    }
    const int d = HexDigit(text[i]);
    if (d < 0) return bad("'" + std::string(1, text[i]) + "' is not a hex digit");
    uuid.bytes[nibble / 2] |= static_cast<std::uint8_t>(nibble % 2 ? d : d << 4);
    ++nibble;
  }
  return uuid;
}

// 128 bits = 2 + 21 x 6: the first character takes the top 2 bits of byte 0.
std::string CompressGuid(const Uuid& uuid) {
  std::string out(22, '0');
  int bit = 0;  // index of the next bit, most significant first
  auto take = [&uuid, &bit](int count) {
    int value = 0;
    for (int i = 0; i < count; ++i, ++bit)
      value = value << 1 | (uuid.bytes[bit / 8] >> (7 - bit % 8) & 1);
    return value;
  };
  out[0] = kIfcAlphabet[take(2)];
  for (int i = 1; i < 22; ++i) out[i] = kIfcAlphabet[take(6)];
  return out;
}

bool IsIfcGlobalId(std::string_view text) {
  if (text.size() != 22) return false;
  for (const char c : text)
    if (IfcDigit(c) < 0) return false;
  return IfcDigit(text[0]) < 4;
}

Result<Uuid> ExpandGlobalId(std::string_view global_id) {
  if (!IsIfcGlobalId(global_id))
    return Error{"'" + std::string(global_id) +
                 "' is not an IFC GlobalId (22 characters of 0-9 A-Z a-z _ $, the first 0-3)"};
  Uuid uuid;
  int bit = 0;
  auto put = [&uuid, &bit](int value, int count) {
    for (int i = count - 1; i >= 0; --i, ++bit)
      if (value >> i & 1) uuid.bytes[bit / 8] |= static_cast<std::uint8_t>(1 << (7 - bit % 8));
  };
  put(IfcDigit(global_id[0]), 2);
  for (int i = 1; i < 22; ++i) put(IfcDigit(global_id[i]), 6);
  return uuid;
}

Uuid NameUuid(std::string_view name) {
  Uuid uuid;
  const std::uint64_t hi = NameHash(name, 1), lo = NameHash(name, 2);
  for (int i = 0; i < 8; ++i) {
    uuid.bytes[i] = static_cast<std::uint8_t>(hi >> (56 - 8 * i));
    uuid.bytes[8 + i] = static_cast<std::uint8_t>(lo >> (56 - 8 * i));
  }
  uuid.bytes[6] = static_cast<std::uint8_t>((uuid.bytes[6] & 0x0f) | 0x80);  // version 8
  uuid.bytes[8] = static_cast<std::uint8_t>((uuid.bytes[8] & 0x3f) | 0x80);  // variant 10
  return uuid;
}

}  // namespace plumbline
