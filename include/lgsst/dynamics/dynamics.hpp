#pragma once
/// \file Umbrella header of the dynamics layer: the Dynamics concept, the robot models and the integrators.

#include <lgsst/dynamics/ackermann.hpp>
#include <lgsst/dynamics/concepts.hpp>
#include <lgsst/dynamics/double_integrator.hpp>
#include <lgsst/dynamics/integration_method.hpp>
#include <lgsst/dynamics/integrators.hpp>
#include <lgsst/dynamics/second_order_car.hpp>
#include <lgsst/dynamics/unicycle.hpp>
