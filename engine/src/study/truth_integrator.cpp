// The truth's integrators by name; see truth_integrator.hpp.
#include "relmc/engine/study/truth_integrator.hpp"

namespace relmc {

std::string_view to_string(truth_integrator i) noexcept
{
    switch (i) {
    case truth_integrator::rkn86:
        return "rkn86";
    case truth_integrator::dop853:
        return "dop853";
    case truth_integrator::cvode:
        return "cvode";
    }
    return "unknown";
}

std::string_view describe(truth_integrator i) noexcept
{
    switch (i) {
    case truth_integrator::rkn86:
        return "RKN 8(6) of Dormand, El-Mikkawy & Prince 1987, SIMD batch: the default";
    case truth_integrator::dop853:
        return "DOP853 of Hairer, Norsett & Wanner, SIMD batch";
    case truth_integrator::cvode:
        return "SUNDIALS CVODE Adams: the reference";
    }
    return "unknown";
}

std::optional<truth_integrator> truth_integrator_from_string(std::string_view name) noexcept
{
    for (const truth_integrator i : all_truth_integrators)
        if (name == to_string(i)) return i;
    return std::nullopt;
}

} // namespace relmc
