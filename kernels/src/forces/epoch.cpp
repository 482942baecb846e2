#include "relmc/kernels/forces/epoch.hpp"

#include <erfa.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace relmc {

namespace {

[[noreturn]] void bad(std::string_view iso, const std::string& what)
{
    throw std::invalid_argument("epoch \"" + std::string(iso) + "\": " + what +
                                " (expected UTC as YYYY-MM-DDTHH:MM:SS[.fff][Z])");
}

// The unsigned integer of exactly n digits at iso[pos..pos+n), named `field` in errors.
int digits(std::string_view iso, std::size_t pos, std::size_t n, const char* field)
{
    if (pos + n > iso.size()) bad(iso, std::string("text ends before the ") + field);
    int v = 0;
    for (std::size_t k = pos; k < pos + n; ++k) {
        const char ch = iso[k];
        if (ch < '0' || ch > '9')
            bad(iso, std::string("bad ") + field + " '" + std::string(iso.substr(pos, n)) + "' (" + std::to_string(n) +
                         " digits expected)");
        v = 10 * v + (ch - '0');
    }
    return v;
}

void expect(std::string_view iso, std::size_t pos, const char* allowed, const char* what)
{
    if (pos >= iso.size() || std::string_view(allowed).find(iso[pos]) == std::string_view::npos)
        bad(iso, std::string("expected ") + what + " at position " + std::to_string(pos));
}

} // namespace

epoch parse_epoch_utc(std::string_view iso)
{
    const int year = digits(iso, 0, 4, "year");
    expect(iso, 4, "-", "'-' after the year");
    const int month = digits(iso, 5, 2, "month");
    expect(iso, 7, "-", "'-' after the month");
    const int day = digits(iso, 8, 2, "day");
    expect(iso, 10, "T ", "'T' or ' ' between date and time");
    const int hour = digits(iso, 11, 2, "hour");
    expect(iso, 13, ":", "':' after the hour");
    const int minute = digits(iso, 14, 2, "minute");
    expect(iso, 16, ":", "':' after the minute");
    digits(iso, 17, 2, "second");
    std::size_t end = 19;
    if (end < iso.size() && iso[end] == '.') {
        ++end;
        const std::size_t first = end;
        while (end < iso.size() && iso[end] >= '0' && iso[end] <= '9') ++end;
        if (end == first) bad(iso, "no digits after the decimal point of the second");
    }
    double second = 0.0;
    {
        const auto [p, ec] = std::from_chars(iso.data() + 17, iso.data() + end, second);
        if (ec != std::errc() || p != iso.data() + end)
            bad(iso, "bad second '" + std::string(iso.substr(17, end - 17)) + "'");
    }
    if (end < iso.size() && iso[end] == 'Z') ++end;
    if (end != iso.size()) bad(iso, "unexpected text '" + std::string(iso.substr(end)) + "' after the time");
    if (year < 1960 || year > 2100)
        bad(iso, "year " + std::to_string(year) + " outside 1960..2100 (UTC leap seconds, eraEpv00's range)");

    epoch e;
    const int s = eraDtf2d("UTC", year, month, day, hour, minute, second, &e.utc1, &e.utc2);
    switch (s) {
    case 0:
    case 1:
        break; // +1: dubious year (after ERFA's leap-second table was last updated), accepted
    case -1:
        bad(iso, "bad year " + std::to_string(year));
    case -2:
        bad(iso, "bad month " + std::to_string(month) + " (1..12)");
    case -3:
        bad(iso,
            "bad day " + std::to_string(day) + " for month " + std::to_string(month) + " of " + std::to_string(year));
    case -4:
        bad(iso, "bad hour " + std::to_string(hour) + " (0..23)");
    case -5:
        bad(iso, "bad minute " + std::to_string(minute) + " (0..59)");
    case -6:
        bad(iso, "bad second " + std::string(iso.substr(17, end - 17)));
    default: // +2, +3: the second is past the end of the day (60 or more without a leap second that day)
        bad(iso, "second " + std::string(iso.substr(17, end - 17)) + " is past the end of this UTC day");
    }
    double tai1 = 0.0, tai2 = 0.0;
    if (eraUtctai(e.utc1, e.utc2, &tai1, &tai2) < 0) bad(iso, "UTC -> TAI conversion failed");
    eraTaitt(tai1, tai2, &e.tt1, &e.tt2);
    e.ut11 = e.utc1;
    e.ut12 = e.utc2;

    int iy = 0, im = 0, id = 0, hmsf[4] = {};
    if (eraD2dtf("UTC", 3, e.utc1, e.utc2, &iy, &im, &id, hmsf) < 0) bad(iso, "date out of ERFA's calendar range");
    char buf[48];
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", iy, im, id, hmsf[0], hmsf[1], hmsf[2],
                  hmsf[3]);
    e.utc_iso = buf;
    return e;
}

double earth_rotation_angle(const epoch& e) noexcept
{
    return eraEra00(e.ut11, e.ut12);
}

double earth_rotation_angle_at(const epoch& e, double t) noexcept
{
    return earth_rotation_angle(e) + earth_rotation_rate * t;
}

mat3 gcrs_to_n(const epoch& e) noexcept
{
    double c[3][3];
    eraC2i06a(e.tt1, e.tt2, c);
    mat3 m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m(i, j) = c[i][j];
    return m;
}

mat3 n_to_earth_fixed(const epoch& e, double t) noexcept
{
    const double th = earth_rotation_angle_at(e, t);
    const double c = std::cos(th), s = std::sin(th);
    mat3 r;
    r << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
    return r;
}

jd2 tt_at(const epoch& e, double t) noexcept
{
    return {e.tt1, e.tt2 + t / 86400.0};
}

} // namespace relmc
