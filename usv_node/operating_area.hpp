// The area the mission may use, in the world plane (metres north and east).
#pragma once

namespace tandem::usv {

struct OperatingArea {
  double x_min_m = 0.0;
  double x_max_m = 200.0;
  double y_min_m = 0.0;
  double y_max_m = 100.0;
};

}  // namespace tandem::usv
