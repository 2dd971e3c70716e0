#include "formulations/contact_factory.hpp"

#include <stdexcept>

#include "formulations/registry.hpp"

namespace bc {
namespace {

const FormulationEntry* entry_for(const ContactSettings& settings) {
  if (settings.formulation == "none") return nullptr;
  const FormulationEntry* entry = find_formulation(settings.formulation);
  if (entry == nullptr) {
    throw std::invalid_argument("unknown contact formulation '" + settings.formulation +
                                "' (registered: " + formulation_names_with_aliases() + ")");
  }
  return entry;
}

void check_sections(const Model& model) {
  for (const Beam& beam : model.beams) {
    if (beam.section < 0) {
      throw std::invalid_argument("beam '" + beam.name + "' has no section: contact needs one");
    }
  }
}

}  // namespace

const std::vector<std::string>& known_formulations() {
  static const std::vector<std::string> names = accepted_formulation_names();
  return names;
}

void check_contact_settings(const Model& model, const ContactSettings& settings) {
  const FormulationEntry* selected = entry_for(settings);
  for (const auto& [name, table] : settings.tables) {
    const FormulationEntry* entry = find_formulation(name);
    if (entry == nullptr || entry->name != name) {
      throw ContactSettingsError("contact." + name,
                                 "no registered formulation of that name (registered: " +
                                     formulation_names_with_aliases() + ")");
    }
    if (entry == selected) continue;
    // Not selected: check keys, types and ranges; a penalty is only needed to run it.
    ContactSettings as_if_selected = settings;
    if (!(as_if_selected.penalty > 0.0)) as_if_selected.penalty = 1.0;
    entry->read_settings(model, as_if_selected);
  }
  if (selected == nullptr) return;
  check_sections(model);
  selected->read_settings(model, settings);
}

std::unique_ptr<ContactFormulation> make_contact_formulation(const Model& model,
                                                             const ContactSettings& settings) {
  const FormulationEntry* entry = entry_for(settings);
  if (entry == nullptr) return nullptr;
  check_sections(model);
  return entry->create(model, settings);
}

}  // namespace bc
