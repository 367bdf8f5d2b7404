#pragma once
// The project's LCM types, identified by the 8-byte fingerprint every LCM message starts with
// (big-endian, equal to the generated type's getHash()). Log tools use it to decode messages of
// any channel without knowing the channel name.
//
//   if (const MessageType* t = find_message_type(data, size)) { ... t->name ... }
//   if (auto h = peek_header(data, size)) { ... h->seq ... }   // evoloco types only
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "lcmtypes/wire_reader.h"

namespace evoloco {

/// One CSV row: column name and formatted value, in field order.
using FlatRow = std::vector<std::pair<std::string, std::string>>;

/// A message flattened for CSV. Scalar fields and fixed/variable arrays go into `row` with
/// indexed names (q[0], foot_force_world[0][2]). Types with a list of nested structs
/// (archive_t's cells) put one row per element into `sub_rows`, exported as a second table.
struct FlatMessage {
  FlatRow row;
  std::string sub_table;  ///< e.g. "cells"; empty when the type has none
  std::vector<FlatRow> sub_rows;
};

struct MessageType {
  const char* name;     ///< "robot_state_t" (getTypeName())
  int64_t fingerprint;  ///< getHash() of the generated type
  bool has_header;      ///< starts with int64 utime, int64 seq
  /// Decodes the whole payload (fingerprint included) and flattens it. False when the bytes do
  /// not decode as this type or leave bytes over.
  bool (*flatten)(std::span<const uint8_t> payload, FlatMessage& out);
  /// Runs the validating decode path (core/transport/message_codec.h) on the payload.
  DecodeStatus (*check)(std::span<const uint8_t> payload);
};

/// Every type of package evoloco.
const std::vector<MessageType>& message_types();

/// The fingerprint of a payload (first 8 bytes, big-endian); nullopt when shorter than 8.
std::optional<int64_t> read_fingerprint(std::span<const uint8_t> payload);

/// The project type of a payload, nullptr for a foreign or too short payload.
const MessageType* find_message_type(std::span<const uint8_t> payload);

struct MessageHeader {
  int64_t utime;
  int64_t seq;
};

/// utime and seq of a message of a known evoloco type that has them (both big-endian int64 at
/// payload offsets 8 and 16); nullopt otherwise. Reads 24 bytes, never decodes the message.
std::optional<MessageHeader> peek_header(std::span<const uint8_t> payload);

}  // namespace evoloco
