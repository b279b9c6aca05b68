#include <boost/test/unit_test.hpp>

#include "walkrun/verify/scaling.h"

BOOST_AUTO_TEST_CASE(placeholder) { BOOST_TEST_MESSAGE("scaling study being written"); }
