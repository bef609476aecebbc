// The predicted roll error and the grade (core/src/prediction.cpp).
#include <doctest/doctest.h>

#include "helpers.hpp"

using namespace magcal;
