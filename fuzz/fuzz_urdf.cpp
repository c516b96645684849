// libFuzzer target for the URDF reader (problems/model/urdf.hpp): any text, read as the chain between
// the link names the seeds use (the catalogue arms' and the bad-URDF corpus'). Bad input must end
// as an InputError; anything else escaping, a crash, or a sanitizer report is a bug.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>

#include "problems/io/json_input.hpp"
#include "problems/model/urdf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const char* const kChains[][2] = {
      {"base", "tool"}, {"panda_link0", "panda_link8"}, {"base", "iiwa_link_ee"}};
  for (const auto& chain : kChains) {
    try {
      rrb::parse_urdf_chain(text, "fuzz.urdf", chain[0], chain[1], Eigen::Vector3d(0.0, 0.0, 0.1),
                            Eigen::Vector3d(0.0, 0.0, -9.81));
    } catch (const rrb::InputError&) {
    }
  }
  return 0;
}
