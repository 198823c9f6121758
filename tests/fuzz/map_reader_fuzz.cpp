// libFuzzer target: the compressor and turbine map readers on any file content. Each input is
// written to a file of this process and read as both; a reader must return a map or an Error
// (with a message that names the file), never crash, hang or give a map with a non-finite
// value.
#include "spool/maps/map_reader.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace {
const std::string& scratch() {
  static const std::string path = "/tmp/spool_map_fuzz_" + std::to_string(::getpid()) + ".csv";
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(scratch().c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  if (std::fclose(f) != 0) std::abort();
  if (auto c = spool::read_compressor_map(scratch())) {
    for (const auto& l : c->lines) {
      if (!std::isfinite(l.corrected_speed.value())) std::abort();
      for (const auto& p : l.points)
        if (!std::isfinite(p.corrected_mass_flow.value()) || !std::isfinite(p.pressure_ratio) || !std::isfinite(p.efficiency)) std::abort();
    }
  } else if (c.error().message.find(scratch()) == std::string::npos) {
    std::abort();
  }
  if (auto t = spool::read_turbine_map(scratch())) {
    for (const auto& l : t->lines) {
      if (!std::isfinite(l.tsp)) std::abort();
      for (const auto& p : l.points)
        if (!std::isfinite(p.pressure_ratio) || !std::isfinite(p.tfp) || !std::isfinite(p.efficiency)) std::abort();
    }
  } else if (t.error().message.find(scratch()) == std::string::npos) {
    std::abort();
  }
  return 0;
}
