// libFuzzer harness: the study parser (study.hpp) on arbitrary bytes. A valid outcome is a study or a
// study_error; anything else (another exception, a crash, a sanitizer report, a hang) is a finding. A parsed study
// must also satisfy the invariants the runner relies on (checked below), so that a parser that lets an
// impossible study through is a finding too.
#include "relmc/engine/study/study.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const relmc::study st = relmc::parse_study_text(text, "fuzz.toml");
        const bool ok = st.total_samples >= 1 && !st.rules.empty() && !st.models.empty() && !st.name.empty() &&
                        st.name.front() != '.' && std::isfinite(st.consts.mu) && st.consts.mu > 0 &&
                        std::isfinite(st.truth.rtol) && std::isfinite(st.truth.atol_m) &&
                        (st.time.explicit_times ? !st.time.t_s.empty() : st.time.orbits >= 1);
        if (!ok) std::abort();
        for (double t : st.time.t_s)
            if (!std::isfinite(t) || t < 0) std::abort();
    } catch (const relmc::study_error&) {
    }
    return 0;
}
