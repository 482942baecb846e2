// gravity_probe FILE DEGREE ORDER: the field acceleration of relmc's kernels for tests/py/check_gravity_field.py.
// Reads lines "x y z" (Earth-fixed position [m]) or "x y z rho_x rho_y rho_z" from stdin and prints, per line, the
// perturbing acceleration "ax ay az" [m/s^2] of degrees 2..DEGREE, orders 0..ORDER (gravity_field_acceleration),
// followed for six inputs by the differential "dax day daz" (gravity_field_daccel), 17 significant digits.
#include "relmc/kernels/forces/gravity_field.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv)
{
    if (argc != 4) {
        std::fprintf(stderr, "usage: gravity_probe FILE DEGREE ORDER < points\n");
        return 2;
    }
    try {
        std::ifstream in(argv[1], std::ios::binary);
        if (!in) throw std::runtime_error(std::string("cannot open ") + argv[1]);
        std::ostringstream ss;
        ss << in.rdbuf();
        const relmc::gravity_field f = relmc::parse_gravity_field(ss.str(), argv[1]);
        const relmc::gravity_terms g = relmc::make_gravity_terms(f, std::atoi(argv[2]), std::atoi(argv[3]));
        std::string line;
        while (std::getline(std::cin, line)) {
            std::istringstream ls(line);
            std::vector<double> v;
            for (double x; ls >> x;) v.push_back(x);
            if (v.size() != 3 && v.size() != 6) continue;
            const relmc::vec3 r(v[0], v[1], v[2]);
            const relmc::vec3 a = relmc::gravity_field_acceleration(g, r);
            std::printf("%.17g %.17g %.17g", a.x(), a.y(), a.z());
            if (v.size() == 6) {
                const relmc::vec3 d = relmc::gravity_field_daccel(g, r, relmc::vec3(v[3], v[4], v[5]));
                std::printf(" %.17g %.17g %.17g", d.x(), d.y(), d.z());
            }
            std::printf("\n");
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gravity_probe: %s\n", e.what());
        return 2;
    }
    return 0;
}
