#include "formulations/contact_factory.hpp"

#include <algorithm>
#include <stdexcept>

#include "formulations/msms/msms_contact.hpp"

namespace bc {

const std::vector<std::string>& known_formulations() {
  static const std::vector<std::string> names{"none", "msms", "point_to_point", "line_to_line",
                                              "node_to_surface"};
  return names;
}

std::unique_ptr<ContactFormulation> make_contact_formulation(const Model& model,
                                                             const ContactSettings& settings) {
  const auto& names = known_formulations();
  if (std::find(names.begin(), names.end(), settings.formulation) == names.end()) {
    throw std::invalid_argument("unknown contact formulation '" + settings.formulation +
                                "' (expected one of none, msms, point_to_point, line_to_line, "
                                "node_to_surface)");
  }
  if (settings.formulation == "none") return nullptr;
  if (!(settings.penalty > 0.0)) {
    throw std::invalid_argument("contact penalty must be > 0 for formulation '" +
                                settings.formulation + "'");
  }
  for (const Beam& beam : model.beams) {
    if (beam.section < 0) {
      throw std::invalid_argument("beam '" + beam.name + "' has no section: contact needs one");
    }
  }
  if (settings.formulation == "msms") return std::make_unique<MsmsContact>(model, settings);
  throw std::invalid_argument("contact formulation '" + settings.formulation +
                              "' is not available in this build yet");
}

}  // namespace bc
