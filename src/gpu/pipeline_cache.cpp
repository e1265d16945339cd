#include "gpu/pipeline_cache.hpp"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "gpu/context_state.hpp"
#include "gpu/shaders.hpp"

namespace vkinterp::detail {

namespace {

constexpr char magic[24] = "vkinterp-pipeline-cache";
constexpr std::uint32_t format_version = 2;

std::uint64_t fnv1a(const char* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ull) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

// The checksum of the tuning (4 bytes, little-endian) followed by the data.
std::uint64_t checksum(std::uint32_t tuning, const char* data, std::size_t n) {
  char t[4];
  for (int i = 0; i < 4; ++i) t[i] = static_cast<char>((tuning >> (8 * i)) & 0xff);
  return fnv1a(data, n, fnv1a(t, 4));
}

template <class T>
void put(std::vector<char>& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    out.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff));
}

template <class T>
T get(const char* p) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= std::uint64_t{static_cast<unsigned char>(p[i])} << (8 * i);
  return static_cast<T>(v);
}

}  // namespace

std::vector<char> wrap_pipeline_cache(const cache_identity& id, const std::vector<char>& data, std::uint32_t tuning) {
  std::vector<char> out(magic, magic + sizeof(magic));
  put(out, format_version);
  put(out, id.vendor_id);
  put(out, id.device_id);
  put(out, id.driver_version);
  out.insert(out.end(), id.uuid.begin(), id.uuid.end());
  put(out, tuning);
  put(out, std::uint64_t{data.size()});
  put(out, checksum(tuning, data.data(), data.size()));
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

std::vector<char> unwrap_pipeline_cache(const std::vector<char>& file, const cache_identity& id, std::string& why,
                                        std::uint32_t* tuning) {
  if (file.size() < cache_header_bytes || std::memcmp(file.data(), magic, sizeof(magic)) != 0) {
    why = "not a vkinterp pipeline cache";
    return {};
  }
  const char* p = file.data() + sizeof(magic);
  if (get<std::uint32_t>(p) != format_version) {
    why = fmt::format("format version {}, expected {}", get<std::uint32_t>(p), format_version);
    return {};
  }
  const auto vendor = get<std::uint32_t>(p + 4), device = get<std::uint32_t>(p + 8),
             driver = get<std::uint32_t>(p + 12);
  if (vendor != id.vendor_id || device != id.device_id || driver != id.driver_version ||
      std::memcmp(p + 16, id.uuid.data(), id.uuid.size()) != 0) {
    why = fmt::format("made by another device or driver (vendor {:#x}, device {:#x}, driver version {:#x})", vendor,
                      device, driver);
    return {};
  }
  const auto tune = get<std::uint32_t>(p + 32);
  const auto size = get<std::uint64_t>(p + 36), sum = get<std::uint64_t>(p + 44);
  if (size != file.size() - cache_header_bytes) {
    why = fmt::format("truncated or extended: {} bytes of data, the header says {}", file.size() - cache_header_bytes,
                      size);
    return {};
  }
  const char* data = file.data() + cache_header_bytes;
  if (checksum(tune, data, size) != sum) {
    why = "damaged: the data does not match its checksum";
    return {};
  }
  if (tune > largest_tuning) {
    why = fmt::format("damaged: tuning {} is not 0 to {}", tune, largest_tuning);
    return {};
  }
  if (tuning) *tuning = tune;
  return std::vector<char>(data, data + size);
}

std::string cache_write_target(const std::string& path, std::string& why) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path target = path;
  if (fs::symlink_status(target, ec).type() == fs::file_type::symlink) {
    target = fs::weakly_canonical(target, ec);
    if (ec) {
      why = fmt::format("cannot resolve the link '{}': {}", path, ec.message());
      return {};
    }
  }
  ec.clear();
  const fs::file_status st = fs::status(target, ec);
  if (st.type() == fs::file_type::not_found) return target.string();
  if (ec || st.type() != fs::file_type::regular) {
    why = fmt::format("'{}' is not a regular file; it is left as it is", target.string());
    return {};
  }
  std::ifstream in(target, std::ios::binary);
  char head[sizeof(magic)] = {};
  in.read(head, sizeof(head));
  const auto got = in.gcount();
  if (got == 0 && fs::file_size(target, ec) == 0 && !ec) return target.string();  // an empty file
  if (got != sizeof(head) || std::memcmp(head, magic, sizeof(magic)) != 0) {
    why = fmt::format("'{}' is not a vkinterp pipeline cache; it is left as it is", target.string());
    return {};
  }
  return target.string();
}

cache_identity identity_of(const context_state& st) {
  VkPhysicalDeviceProperties props{};
  st.vk.vkGetPhysicalDeviceProperties(st.physical_device, &props);
  cache_identity id;
  id.vendor_id = props.vendorID;
  id.device_id = props.deviceID;
  id.driver_version = props.driverVersion;
  std::copy(std::begin(props.pipelineCacheUUID), std::end(props.pipelineCacheUUID), id.uuid.begin());
  return id;
}

cache_file read_cache_file(const context_state& st, const std::string& path) {
  cache_file out;
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) return out;
  if (status.type() != std::filesystem::file_type::regular) {
    out.why = "not a regular file";
    return out;
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<char> file;
  try {
    file.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::exception&) {
    in.setstate(std::ios::failbit);
  }
  if (!in && !in.eof()) {
    out.why = "cannot be read";
    return out;
  }
  out.data = unwrap_pipeline_cache(file, identity_of(st), out.why, &out.tuning);
  return out;
}

}  // namespace vkinterp::detail

namespace vkinterp {

std::string default_pipeline_cache() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("VKINTERP_PIPELINE_CACHE")) {
    return std::string(env) == "none" ? std::string() : std::string(env);
  }
  fs::path folder;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && fs::path(xdg).is_absolute()) {
    folder = xdg;
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    folder = fs::path(home) / ".cache";
  } else {
    return {};
  }
  folder /= "vkinterp";
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return {};
  return (folder / "pipeline-cache.bin").string();
}

}  // namespace vkinterp
