#include "formulations/contact_formulation.hpp"

namespace bc {

std::string_view to_string(LocalStatus status) {
  switch (status) {
    case LocalStatus::converged: return "converged";
    case LocalStatus::outside_element: return "outside_element";
    case LocalStatus::intersection_root: return "intersection_root";
    case LocalStatus::near_parallel: return "near_parallel";
    case LocalStatus::not_converged: return "not_converged";
    case LocalStatus::normals_not_opposed: return "normals_not_opposed";
  }
  return "unknown";
}

}  // namespace bc
