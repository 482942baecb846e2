#include "case_input.hpp"

#include "relmc/engine/study/study.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace relmc::cli {

namespace {

std::string trim(std::string s)
{
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string{} : s.substr(b, e - b + 1);
}

} // namespace

std::vector<std::string> split_list(const std::string& text)
{
    std::vector<std::string> items;
    std::size_t pos = 0;
    while (true) {
        const std::size_t comma = text.find(',', pos);
        items.push_back(trim(text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos)));
        if (comma == std::string::npos) return items;
        pos = comma + 1;
    }
}

std::vector<std::string> split_nonempty_list(const std::string& flag, const std::string& text)
{
    std::vector<std::string> items = split_list(text);
    for (std::size_t k = 0; k < items.size(); ++k)
        if (items[k].empty())
            throw input_error(text.find_first_not_of(" \t") == std::string::npos
                                  ? fmt::format("{}: the list is empty", flag)
                                  : fmt::format("{}: item {} of '{}' is empty (a doubled or trailing comma?)", flag,
                                                k + 1, text.size() > 60 ? text.substr(0, 60) + "..." : text));
    return items;
}

key_values split_key_values(const std::string& flag, const std::string& text)
{
    key_values kv{flag, {}};
    if (text.empty()) return kv; // the flag not given
    for (const std::string& item : split_nonempty_list(flag, text)) {
        const std::size_t eq = item.find('=');
        if (eq == std::string::npos)
            throw input_error(fmt::format("{}: '{}' is not of the form key=value", flag, item));
        const std::string key = trim(item.substr(0, eq));
        for (const auto& [k, v] : kv.items)
            if (k == key) throw input_error(fmt::format("{}: {} is given twice", flag, key));
        kv.items.emplace_back(key, trim(item.substr(eq + 1)));
    }
    return kv;
}

keyed_values numbers_of(const key_values& kv)
{
    keyed_values items;
    for (const auto& [key, value] : kv.items) items.emplace_back(key, parse_number(kv.flag, key, value));
    return items;
}

std::vector<double> parse_times(const std::string& text)
{
    std::vector<double> t;
    for (const std::string& item : split_nonempty_list("--t_s", text))
        t.push_back(parse_number("--t_s", fmt::format("time #{}", t.size() + 1), item));
    check_times(t);
    return t;
}

elements parse_chief(const std::string& text, const constants& c)
{
    return chief_from_values(numbers_of(split_key_values("--chief", text)), c);
}

deputy_components parse_deputy(const std::string& text)
{
    return deputy_from_values(numbers_of(split_key_values("--deputy", text)));
}

rule_params parse_rule_params(const std::string& text, rule_id rule)
{
    return rule_params_from_values(numbers_of(split_key_values("--param", text)), rule);
}

std::vector<double> parse_model_options(const std::string& text, const model_entry& model)
{
    return model_options_from_texts(text.empty() ? keyed_texts{} : split_key_values("--option", text).items, model);
}

} // namespace relmc::cli
