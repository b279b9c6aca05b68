#include <boost/test/unit_test.hpp>
#include <chrono>
#include <iostream>

#include "walkrun/verify/symbolic.h"

using namespace walkrun;

BOOST_AUTO_TEST_CASE(every_check_passes) {
  for (const std::string& name : symbolic_check_names()) {
    const auto t0 = std::chrono::steady_clock::now();
    const SymbolicCheck c = symbolic_check(name, 100, 1);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << c.name << " " << c.samples << " " << c.max_relative_error << " " << s << "s  worst: " << c.worst << "\n";
    BOOST_TEST(c.passed());
  }
}
