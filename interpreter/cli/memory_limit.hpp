// The memory ceiling of every pgolog command (--max-memory SIZE, default
// three quarters of physical memory): exhausting it makes allocation fail,
// which pgolog reports as a clear error, before the OS kills the process.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

namespace pg::cli {

// "4G", "512M", "1.5G", "800K", "100000" (bytes); suffixes are powers of
// 1024, case-insensitive, an optional trailing 'B' or "iB". nullopt if not a size.
std::optional<uint64_t> parse_size(const std::string& text);
// Three quarters of physical memory (0 when unknown).
uint64_t default_memory_ceiling();
// Limits the address space to `bytes` plus kReservedSlack for reserved but
// mostly untouched regions (the 1 GiB main stack, thread stacks, malloc
// arenas). Does nothing under AddressSanitizer (its shadow memory reserves
// terabytes) or when bytes is 0.
void apply_memory_ceiling(uint64_t bytes);
// The ceiling applied ("" when none): "18 GiB", for the out-of-memory message.
std::string memory_ceiling_text();

inline constexpr uint64_t kReservedSlack = uint64_t(3) << 29;  // 1.5 GiB

}  // namespace pg::cli
