// The registry of the truth's forces: each force declared once, by an entry giving the name study files and the
// command line use, the formulas it implements, where it holds, and the switch of force_model (forces.hpp) that
// turns it on. Everything that names forces reads this list: the study parser ([truth] forces) and its messages,
// the CLI's --forces, `relmc validate`, `relmc models` (text, --json, --markdown: docs/studies.md's generated
// section). The formulas themselves are in a file each (kernels/src/forces/force_two_body.hpp, force_j2.hpp,
// force_moon.hpp), summed by forces.cpp in one vectorized expression (accelerations_block: one pass over the
// geometry for two-body and J2); docs/adding-a-model.md, "Adding a force", lists what a new force touches.
#pragma once

#include "relmc/kernels/forces/forces.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace relmc {

struct force_entry {
    std::string_view name;     //!< identifier in study files ([truth] forces) and on the command line (--forces)
    std::string_view source;   //!< the acceleration and the differential form implemented (forces.hpp)
    std::string_view validity; //!< where the model of the force holds
    bool force_model::*on;     //!< the switch of force_model this force sets
    bool required;             //!< every force model includes it (the central term the others perturb)
};

// A force of the registry. Compares by identity: there is one entry per force.
using force_id = const force_entry*;

// Registered forces, in the order listings show them.
[[nodiscard]] std::span<const force_id> force_registry() noexcept;
[[nodiscard]] std::optional<force_id> force_from_name(std::string_view name) noexcept;
// The registered forces' names, comma separated (for messages).
[[nodiscard]] std::string force_names();
// Every registered force switched off (the Moon's parameters kept): the start of a list of forces given by name.
void switch_off_all_forces(force_model& fm) noexcept;
// A required force that fm leaves off, if any (a force list given by name must include it).
[[nodiscard]] std::optional<force_id> missing_required_force(const force_model& fm) noexcept;
// The forces fm turns on, in registry order.
[[nodiscard]] std::vector<force_id> enabled_forces(const force_model& fm);
// Their names joined by `separator` (e.g. "two_body + j2").
[[nodiscard]] std::string enabled_force_names(const force_model& fm, std::string_view separator);
// The forces of a truth whose forces are not named: force_model{}'s switches, the required two-body term alone. A
// study without [truth] forces and relmc propagate / init without --forces read it, so that one case gives one truth
// in both (docs/studies.md, [truth]).
[[nodiscard]] std::vector<std::string> default_force_names();

} // namespace relmc
