#include "formulations/registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "formulations/all_angle/all_angle_contact.hpp"
#include "formulations/line_to_line/ltl_contact.hpp"
#include "formulations/msms/msms_contact.hpp"
#include "formulations/node_to_surface/nts_contact.hpp"
#include "formulations/point_to_point/ptp_contact.hpp"

namespace bc {

const std::vector<FormulationEntry>& formulation_registry() {
  // One line per formulation; the entry itself lives in the formulation's folder.
  static const std::vector<FormulationEntry> registry{
      msms_formulation_entry(),
      point_to_point_formulation_entry(),
      line_to_line_formulation_entry(),
      all_angle_formulation_entry(),
      node_to_surface_formulation_entry(),
  };
  return registry;
}

const FormulationEntry* find_formulation(std::string_view name) {
  for (const FormulationEntry& entry : formulation_registry()) {
    if (entry.name == name) return &entry;
    if (std::find(entry.aliases.begin(), entry.aliases.end(), name) != entry.aliases.end()) {
      return &entry;
    }
  }
  return nullptr;
}

std::vector<std::string> formulation_names() {
  std::vector<std::string> names{"none"};
  for (const FormulationEntry& entry : formulation_registry()) names.push_back(entry.name);
  return names;
}

std::vector<std::string> accepted_formulation_names() {
  std::vector<std::string> names = formulation_names();
  for (const FormulationEntry& entry : formulation_registry()) {
    names.insert(names.end(), entry.aliases.begin(), entry.aliases.end());
  }
  return names;
}

std::string formulation_names_with_aliases() {
  std::string text = "none";
  for (const FormulationEntry& entry : formulation_registry()) {
    text += ", " + entry.name;
    if (entry.aliases.empty()) continue;
    text += " (";
    for (std::size_t i = 0; i < entry.aliases.size(); ++i) {
      if (i > 0) text += ", ";
      text += entry.aliases[i];
    }
    text += ")";
  }
  return text;
}

std::string formulation_support_table() {
  std::string table =
      "| formulation | aliases | sections | crossing angles | points per pair | penalty | "
      "method | maths |\n|---|---|---|---|---|---|---|---|\n";
  for (const FormulationEntry& entry : formulation_registry()) {
    std::string aliases;
    for (const std::string& alias : entry.aliases) {
      if (!aliases.empty()) aliases += ", ";
      aliases += '`';
      aliases += alias;
      aliases += '`';
    }
    table += "| `" + entry.name + "` | " + (aliases.empty() ? "–" : aliases) + " | " +
             entry.capability.sections + " | " + entry.capability.crossing_angles + " | " +
             entry.capability.points_per_pair + " | " + entry.capability.penalty_unit + " | " +
             entry.summary + " | " + entry.documentation + " |\n";
  }
  return table;
}

PenaltyChoice choose_penalty(const ContactSettings& settings, const SettingsReader& reader,
                             std::string_view formulation, double scale,
                             std::string_view scale_text) {
  PenaltyChoice choice;
  if (const std::optional<double> own = reader.optional_positive("penalty")) {
    choice.value = *own;
    choice.source = "[contact." + std::string(formulation) + "] penalty";
    return choice;
  }
  if (!(settings.penalty > 0.0)) {
    reader.fail("penalty", "contact penalty must be > 0 for formulation '" +
                               std::string(formulation) +
                               "': give [contact] penalty (or penalty "
                               "in [contact." +
                               std::string(formulation) + "])");
  }
  choice.value = settings.penalty * scale;
  choice.source = "[contact] penalty";
  if (!scale_text.empty()) {
    choice.source += ' ';
    choice.source += scale_text;
  }
  return choice;
}

}  // namespace bc
