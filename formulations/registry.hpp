// The registry of contact formulations: the one place where each formulation is
// listed with its name, aliases, capabilities, settings keys and factory. The
// scene reader, the command line (names and help), the README's support table
// (`beamcontact formulations --markdown`) and the factory all read this table, so
// adding a formulation is one entry in formulations/registry.cpp plus the
// formulation's own folder (docs/architecture.md "Adding a formulation").
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "beams/model.hpp"
#include "formulations/contact_formulation.hpp"
#include "formulations/contact_settings.hpp"

namespace bc {

/// What a formulation handles, as shown in the support table.
struct FormulationCapability {
  std::string sections;         ///< e.g. "superellipse n ≥ 2"
  std::string crossing_angles;  ///< e.g. "all but near-parallel (reported near_parallel)"
  std::string points_per_pair;  ///< e.g. "1", "Gauss points of the slave"
  std::string penalty_unit;     ///< unit of its penalty: "N/m", "N/m²", "N/m³"
};

/// The settings a formulation used, "key = value" in reading order (defaults included).
using SettingsUsed = std::vector<std::pair<std::string, std::string>>;

struct FormulationEntry {
  std::string name;                  ///< canonical, as written in results
  std::vector<std::string> aliases;  ///< accepted on input (e.g. "ptp")
  std::string summary;               ///< one line: the method and its source
  std::string documentation;         ///< section of docs/formulation.md, e.g. "§4–§6"
  FormulationCapability capability;
  std::vector<std::string_view> setting_keys;  ///< keys of [contact.<name>]
  /// Read and validate the formulation's settings (throws ContactSettingsError).
  std::function<SettingsUsed(const Model&, const ContactSettings&)> read_settings;
  /// The formulation for a model (settings valid: read_settings succeeded).
  std::function<std::unique_ptr<ContactFormulation>(const Model&, const ContactSettings&)> create;
};

/// Every registered formulation, in the order of the support table.
const std::vector<FormulationEntry>& formulation_registry();

/// The entry whose name or alias is `name`, or null.
const FormulationEntry* find_formulation(std::string_view name);

/// "none" and the canonical names, for messages and help texts.
std::vector<std::string> formulation_names();
/// formulation_names() and every alias: what input may say.
std::vector<std::string> accepted_formulation_names();
/// "none, msms, point_to_point (ptp), ...".
std::string formulation_names_with_aliases();

/// The support table as Markdown (one row per formulation), as in README.md.
std::string formulation_support_table();

/// The penalty a formulation runs with, and where it came from.
struct PenaltyChoice {
  double value = 0.0;
  std::string source;  ///< "[contact.<name>] penalty" or "[contact] penalty × …"
};

/// The formulation's penalty: its own key `penalty` of [contact.<name>] if given,
/// else the [contact] penalty ε [N/m] times `scale` (1 for a point penalty; a
/// formulation with a line or pressure penalty passes 1/ℓ or 1/ℓ² and says so in
/// `scale_text`). ContactSettingsError naming both keys when neither is > 0.
PenaltyChoice choose_penalty(const ContactSettings& settings, const SettingsReader& reader,
                             std::string_view formulation, double scale,
                             std::string_view scale_text);

/// Fills entry.read_settings and entry.create for a formulation class F with settings
/// struct S read by `read` (S has members `PenaltyChoice penalty`); F is constructed as
/// F(model, contact settings, S, settings used).
template <class F, class S>
void bind_formulation(FormulationEntry& entry,
                      S (*read)(const Model&, const ContactSettings&, const SettingsReader&)) {
  const auto read_with_record = [name = entry.name, keys = entry.setting_keys, read](
                                    const Model& model, const ContactSettings& settings,
                                    SettingsUsed& used) {
    static const FormulationTable kEmpty;
    const auto table = settings.tables.find(name);
    const SettingsReader reader(table == settings.tables.end() ? kEmpty : table->second,
                                "contact." + name, keys);
    S parsed = read(model, settings, reader);
    used = {{"penalty", format_setting(parsed.penalty.value)},
            {"penalty_source", parsed.penalty.source}};
    for (const auto& entry_used : reader.used()) {
      if (entry_used.first != "penalty") used.push_back(entry_used);
    }
    return parsed;
  };
  entry.read_settings = [read_with_record](const Model& model, const ContactSettings& settings) {
    SettingsUsed used;
    read_with_record(model, settings, used);
    return used;
  };
  entry.create = [read_with_record](const Model& model, const ContactSettings& settings) {
    SettingsUsed used;
    S parsed = read_with_record(model, settings, used);
    return std::unique_ptr<ContactFormulation>(
        std::make_unique<F>(model, settings, std::move(parsed), std::move(used)));
  };
}

}  // namespace bc
