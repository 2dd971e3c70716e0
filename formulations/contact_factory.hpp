// Creates the contact formulation a scene asks for (ContactSettings::formulation).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "beams/model.hpp"
#include "formulations/contact_formulation.hpp"

namespace bc {

/// The formulation names a scene may give, "none" first.
const std::vector<std::string>& known_formulations();

/// The formulation for `settings`, or null for "none". Throws std::invalid_argument
/// for an unknown name, a non-positive penalty, or a formulation that cannot handle
/// the model.
std::unique_ptr<ContactFormulation> make_contact_formulation(const Model& model,
                                                             const ContactSettings& settings);

}  // namespace bc
