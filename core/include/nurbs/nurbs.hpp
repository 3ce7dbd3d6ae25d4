#pragma once
// Umbrella header of the core: curves, evaluation, interpolators.
#include "nurbs/basic_interpolator.hpp"
#include "nurbs/basis_functions.hpp"
#include "nurbs/curve_error.hpp"
#include "nurbs/evaluate.hpp"
#include "nurbs/interpolator.hpp"
#include "nurbs/knot_span.hpp"
#include "nurbs/limits.hpp"
#include "nurbs/nurbs_curve.hpp"
#include "nurbs/parameter_update.hpp"
#include "nurbs/period.hpp"
#include "nurbs/variants.hpp"
#include "nurbs/vec3.hpp"
