// Creates the contact formulation a scene asks for (ContactSettings::formulation),
// through the registry (formulations/registry.hpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "beams/model.hpp"
#include "formulations/contact_formulation.hpp"
#include "formulations/contact_settings.hpp"

namespace bc {

/// The formulation names input may give: "none", the registered names and aliases.
const std::vector<std::string>& known_formulations();

/// The formulation for `settings`, or null for "none". Checks, in this order: the
/// name (unknown → std::invalid_argument listing the registered ones, before any
/// parameter is looked at), every beam has a section, then the formulation's own
/// settings (ContactSettingsError, an std::invalid_argument naming the key).
std::unique_ptr<ContactFormulation> make_contact_formulation(const Model& model,
                                                             const ContactSettings& settings);

/// Validate `settings` for `model` without building anything heavy: the formulation
/// name and the settings of every [contact.<name>] table present and of the selected
/// formulation. Same exceptions as make_contact_formulation.
void check_contact_settings(const Model& model, const ContactSettings& settings);

}  // namespace bc
