#include <boost/test/unit_test.hpp>

#include "walkrun/verify/symbolic.h"

BOOST_AUTO_TEST_CASE(placeholder) { BOOST_TEST_MESSAGE("symbolic checks being written"); }
