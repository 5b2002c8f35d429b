// The C headers compile as C++ (every bundled pair's, together): what a ros2_control hardware
// interface or other C++ controller includes. Checked by tests/c_firmware_loop.rs
// (c++ -std=c++17 -fsyntax-only -Wall -Wextra -Werror).
#include "coopdyn.h"
#include "coopdyn_dual_panda.h"
#include "coopdyn_planar_pair.h"
#include "coopdyn_quad_mixed.h"
#include "coopdyn_tri_ur5.h"
#include "coopdyn_ur5_pair.h"
#include "coopdyn_ur5_panda.h"

static_assert(sizeof(coopdyn_status) == 8, "coopdyn_status is 64 bits");
static_assert(COOPDYN_UR5_PAIR_JOINTS == 12, "ur5_pair has 12 joints");

int main() {
    coopdyn_config cfg = coopdyn_config_default();
    coopdyn_ur5_pair_tracking_state tracking{};
    double q[COOPDYN_UR5_PAIR_JOINTS] = {};
    double tau[COOPDYN_UR5_PAIR_JOINTS] = {};
    coopdyn_status st = coopdyn_ur5_pair_tick(q, q, q, q, &cfg, tau);
    (void)tracking;
    return COOPDYN_STATUS_IS_FATAL(st) ? 1 : 0;
}
