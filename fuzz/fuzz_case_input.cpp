// libFuzzer harness: the command line's single-case parsing (engine/cli/case_input.hpp), i.e. what
// `relmc init` / `relmc propagate` do with --chief, --deputy, --t_s, --param and --j2 before any maths. The input
// is split at the first three newlines into the four flag values. A valid outcome is a value or an input_error;
// a value outside the shared domains (domains.hpp) is a finding.
#include "case_input.hpp"
#include "relmc/kernels/rules/circle_designs.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace relmc;
    const std::string in(reinterpret_cast<const char*>(data), size);
    std::string part[4];
    std::size_t at = 0;
    for (int k = 0; k < 4; ++k) {
        const std::size_t nl = k < 3 ? in.find('\n', at) : std::string::npos;
        part[k] = in.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
        if (nl == std::string::npos) break;
        at = nl + 1;
    }
    try {
        const elements el = cli::parse_chief(part[0], egm2008);
        if (!(el.a * (1 - el.e) > egm2008.r_e) || !param_domain(param_id::a).contains(el.a) || !(el.e >= 0 && el.e < 1))
            std::abort();
    } catch (const cli::input_error&) {
    }
    try {
        const cli::deputy_components d = cli::parse_deputy(part[1]);
        for (const auto& c : d)
            if (c && !std::isfinite(*c)) std::abort();
    } catch (const cli::input_error&) {
    }
    try {
        for (double t : cli::parse_times(part[2]))
            if (!domains::time_s.contains(t)) std::abort();
    } catch (const cli::input_error&) {
    }
    try {
        (void)cli::parse_rule_params(part[3], &zhang_circle_init);
        (void)cli::split_key_values("--param", part[3]);
    } catch (const cli::input_error&) {
    }
    return 0;
}
