// The classical segmenter's built-in parameters: written by
// tools/fit_classical_segmenter (tools/train_segmenter.sh) from the
// rendered training set, the same as models/classical_segmenter.yaml.
#include "uav_node/perception/segmenter.hpp"

namespace tandem::uav {

ClassicalModel default_classical_model() {
  ClassicalModel m;
  m.scale = 0.5;
  m.contrast_window_px = 5;
  m.mean[0][0] = 48.32959625;
  m.mean[0][1] = 121.0530295;
  m.mean[0][2] = 123.8269621;
  m.mean[0][3] = 7.62718822;
  m.inverse_covariance[0][0][0] = 0.002990107778;
  m.inverse_covariance[0][0][1] = 0.008281669895;
  m.inverse_covariance[0][0][2] = 0.004592845919;
  m.inverse_covariance[0][0][3] = -0.003596959561;
  m.inverse_covariance[0][1][0] = 0.008281669895;
  m.inverse_covariance[0][1][1] = 0.07132648015;
  m.inverse_covariance[0][1][2] = 0.0463632702;
  m.inverse_covariance[0][1][3] = -0.007926737825;
  m.inverse_covariance[0][2][0] = 0.004592845919;
  m.inverse_covariance[0][2][1] = 0.0463632702;
  m.inverse_covariance[0][2][2] = 0.04703877367;
  m.inverse_covariance[0][2][3] = -0.005141085139;
  m.inverse_covariance[0][3][0] = -0.003596959561;
  m.inverse_covariance[0][3][1] = -0.007926737825;
  m.inverse_covariance[0][3][2] = -0.005141085139;
  m.inverse_covariance[0][3][3] = 0.01535126943;
  m.log_normaliser[0] = -8.854923551;
  m.mean[1][0] = 97.23428252;
  m.mean[1][1] = 119.8496054;
  m.mean[1][2] = 144.7895977;
  m.mean[1][3] = 13.6799128;
  m.inverse_covariance[1][0][0] = 0.0009411814698;
  m.inverse_covariance[1][0][1] = -0.0009348220851;
  m.inverse_covariance[1][0][2] = -0.001864581834;
  m.inverse_covariance[1][0][3] = -0.001463435419;
  m.inverse_covariance[1][1][0] = -0.0009348220851;
  m.inverse_covariance[1][1][1] = 0.01166934311;
  m.inverse_covariance[1][1][2] = 0.01143196137;
  m.inverse_covariance[1][1][3] = 0.001200765541;
  m.inverse_covariance[1][2][0] = -0.001864581834;
  m.inverse_covariance[1][2][1] = 0.01143196137;
  m.inverse_covariance[1][2][2] = 0.01737219177;
  m.inverse_covariance[1][2][3] = 0.003234289959;
  m.inverse_covariance[1][3][0] = -0.001463435419;
  m.inverse_covariance[1][3][1] = 0.001200765541;
  m.inverse_covariance[1][3][2] = 0.003234289959;
  m.inverse_covariance[1][3][3] = 0.01276418229;
  m.log_normaliser[1] = -12.81448672;
  return m;
}

}  // namespace tandem::uav
