#include "dlc/protocol/role.h"

#include <stdexcept>

namespace dlc {

Role Role::Parse(const std::string& name) {
  if (name == "coordinator") return Coordinator();
  if (name == "plant") return Plant();
  if (name.rfind("axis", 0) == 0 && name.size() > 4 && name.size() <= 8) {
    bool digits = true;
    for (std::size_t i = 4; i < name.size(); ++i) digits = digits && name[i] >= '0' && name[i] <= '9';
    if (digits) return Axis(std::stoi(name.substr(4)));
  }
  throw std::invalid_argument("'" + name + "' is not a role: coordinator, plant or axis<i> (e.g. axis0)");
}

Role Role::FromSigner(std::int32_t signer) {
  if (signer < 0) throw std::invalid_argument("signer " + std::to_string(signer) + " names no role");
  return Role(signer);
}

std::string Role::name() const {
  if (signer_ == kCoordinator) return "coordinator";
  if (signer_ == kPlant) return "plant";
  return "axis" + std::to_string(axis());
}

}  // namespace dlc
