// A 1 kHz control loop from C++ with the typed ASMC API and the "paper" preset.
//
// The generated headers carry extern "C", so C++ includes them as they are
// and links the C library (CMake: wmr_asmc::controller or
// wmr_asmc::controller_float).  As in examples/c, the robot is simulated by the
// generated plant model (wmr_plant_rk4, the nominal robot without
// disturbance) and the reference is the generated straight line; a real
// program reads its sensors instead.
//
//   cc -std=c99 -O2 -c generated/float/wmr_controller.c generated/float/wmr_asmc_controller.c
//      generated/float/wmr_plant_rk4.c generated/float/wmr_reference_line.c      (one command)
//   c++ -std=c++11 -O2 -Igenerated/float examples/cpp/main.cpp wmr_*.o -lm -o example_cpp
//   ./example_cpp
//
// Exits 1 if a step faulted or the robot did not converge onto the line.
#include <array>
#include <cmath>
#include <cstdio>

#include "wmr_asmc_controller.h"
#include "wmr_plant_rk4.h"
#include "wmr_reference_line.h"

namespace {

using Parameters = std::array<wmr_real, WMR_NP_CONTROLLER>;
using Reference = std::array<wmr_real, WMR_NREF>;

// The simulated robot: the controller's nominal robot and motors, at rest at the origin.
class SimulatedRobot {
public:
    explicit SimulatedRobot(const Parameters &parameters)
    {
        plant_.fill(0);  // no disturbance, no payload step
        state_.fill(0);
        const int shared[][2] = {
            {WMR_PLANT_PARAMETER_MASS, WMR_CONTROLLER_PARAMETER_MASS},
            {WMR_PLANT_PARAMETER_INERTIA, WMR_CONTROLLER_PARAMETER_INERTIA},
            {WMR_PLANT_PARAMETER_WHEEL_SEPARATION, WMR_CONTROLLER_PARAMETER_WHEEL_SEPARATION},
            {WMR_PLANT_PARAMETER_WHEEL_RADIUS, WMR_CONTROLLER_PARAMETER_WHEEL_RADIUS},
            {WMR_PLANT_PARAMETER_ARMATURE_RESISTANCE, WMR_CONTROLLER_PARAMETER_ARMATURE_RESISTANCE},
            {WMR_PLANT_PARAMETER_TORQUE_CONSTANT, WMR_CONTROLLER_PARAMETER_TORQUE_CONSTANT},
            {WMR_PLANT_PARAMETER_BACK_EMF_CONSTANT, WMR_CONTROLLER_PARAMETER_BACK_EMF_CONSTANT},
            {WMR_PLANT_PARAMETER_GEAR_RATIO, WMR_CONTROLLER_PARAMETER_GEAR_RATIO},
        };
        for (const auto &pair : shared) {
            plant_[pair[0]] = parameters[pair[1]];
        }
    }

    const wmr_real *pose() const { return &state_[WMR_PLANT_STATE_X]; }
    const wmr_real *velocity() const { return &state_[WMR_PLANT_STATE_V]; }

    // One period dt [s] with the voltages held (zero-order hold).
    void advance(const wmr_real voltage[WMR_NWHEELS], wmr_real t, wmr_real dt)
    {
        std::array<wmr_real, WMR_NX_PLANT> next{};
        const wmr_real *arg[wmr_plant_rk4_SZ_ARG] = {state_.data(), voltage, &t, &dt,
                                                     plant_.data()};
        wmr_real *res[wmr_plant_rk4_SZ_RES] = {next.data()};
        int iw[wmr_plant_rk4_SZ_IW + 1];
        wmr_real w[wmr_plant_rk4_SZ_W + 1];
        wmr_plant_rk4(arg, res, iw, w, 0);
        state_ = next;
    }

private:
    std::array<wmr_real, WMR_NP_PLANT> plant_{};
    std::array<wmr_real, WMR_NX_PLANT> state_{};
};

Reference reference_at(wmr_real t)
{
    Reference sample{};
    const wmr_real *arg[wmr_reference_line_SZ_ARG] = {&t};
    wmr_real *res[wmr_reference_line_SZ_RES] = {sample.data()};
    int iw[wmr_reference_line_SZ_IW + 1];
    wmr_real w[wmr_reference_line_SZ_W + 1];
    wmr_reference_line(arg, res, iw, w, 0);
    return sample;
}

}  // namespace

int main()
{
    Parameters parameters{};
    std::array<wmr_real, 2> initial_gamma{};
    wmr_parameters_paper(parameters.data());
    wmr_initial_gamma_paper(initial_gamma.data());
    const wmr_real period = parameters[WMR_CONTROLLER_PARAMETER_SAMPLE_PERIOD];

    wmr_asmc_controller controller;
    if (wmr_asmc_controller_init(&controller, parameters.data(), initial_gamma.data())
            != WMR_STATUS_OK) {
        std::fprintf(stderr, "example: the preset was refused\n");
        return 1;
    }
    std::printf("wmr-asmc %s (C++), model %.12s..., %s build, %g Hz\n", WMR_ASMC_VERSION,
                WMR_ASMC_MODEL_HASH, sizeof(wmr_real) == sizeof(double) ? "double" : "float",
                1.0 / static_cast<double>(period));

    SimulatedRobot robot(parameters);
    wmr_controller_output output{};
    const int samples = 20000;  // 20 s, as the line scenario
    int faults = 0;
    for (int sample = 0; sample < samples; ++sample) {
        const wmr_real t = static_cast<wmr_real>(sample) * period;
        const Reference reference = reference_at(t);
        if (wmr_asmc_controller_step(&controller, robot.pose(), robot.velocity(),
                                     reference.data(), &output) != WMR_STATUS_OK) {
            ++faults;  // output is all zero: the motors stop
        }
        robot.advance(output.voltage, t, period);
    }

    const double distance = std::hypot(static_cast<double>(output.tracking_error[WMR_TRACKING_ERROR_X_E]),
                                       static_cast<double>(output.tracking_error[WMR_TRACKING_ERROR_Y_E]));
    std::printf("after %d samples: position error %.3g m, Gamma_hat (%.3g, %.3g), faults %d\n",
                samples, distance, static_cast<double>(controller.gamma_1),
                static_cast<double>(controller.gamma_2), faults);
    return faults == 0 && distance < 0.02 ? 0 : 1;
}
