#pragma once
// The pipeline cache file: Vulkan's cache data behind a header that names the device and driver
// it was made by and checks the data, so that a stale or damaged file is recognised and ignored
// rather than handed to the driver.
//
// Layout (little-endian): "vkinterp-pipeline-cache\0" (24 bytes), format version (u32),
// vendorID (u32), deviceID (u32), driverVersion (u32), pipelineCacheUUID (16 bytes), the
// engine's tuning (u32: the output path measured on this device, 0 none, 1 texel buffer,
// 2 storage buffer, 3 storage buffer in 64-bit words), data size (u64), FNV-1a 64 of the tuning's 4 bytes and the data
// (u64), then the data.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vkinterp::detail {

struct cache_identity {
  std::uint32_t vendor_id = 0, device_id = 0, driver_version = 0;
  std::array<std::uint8_t, 16> uuid{};
};

inline constexpr std::size_t cache_header_bytes = 24 + 4 * 4 + 16 + 4 + 8 + 8;

std::vector<char> wrap_pipeline_cache(const cache_identity& id, const std::vector<char>& data,
                                      std::uint32_t tuning = 0);

// The data of `file` when it was made for `id` and is intact, and its tuning into `*tuning`;
// else empty (and no tuning), with the reason.
std::vector<char> unwrap_pipeline_cache(const std::vector<char>& file, const cache_identity& id, std::string& why,
                                        std::uint32_t* tuning = nullptr);

// Where the cache file at `path` may be written: the path itself, or the file a symbolic link
// there points to. Empty, with the reason, where what is there must be left as it is: not a
// regular file (a directory, a device), or a file with other contents than a vkinterp pipeline
// cache (an empty file may be replaced).
std::string cache_write_target(const std::string& path, std::string& why);

struct context_state;

// The identity of `st`'s device and driver, as the header records it.
cache_identity identity_of(const context_state& st);

// The pipeline cache file as read once, before the engine is made: the driver's data and the
// measured output path when it was made for this device and is intact; otherwise nothing, and
// the reason (empty where there is no file).
struct cache_file {
  std::vector<char> data;
  std::uint32_t tuning = 0;
  std::string why;
};

// Reads the cache file at `path` for `st`'s device (docs/EMBEDDING.md, "Pipeline cache").
cache_file read_cache_file(const context_state& st, const std::string& path);

}  // namespace vkinterp::detail
