#include "relmc/engine/version.hpp"

#include <fmt/core.h>

int main()
{
    fmt::print("relmc {} ({})\n", relmc::engine_version(), relmc::engine_commit());
    return 0;
}
