#include "uav_node/perception/segmenter.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "shared/core/config_reader.hpp"

namespace tandem::uav {

// --- the network --------------------------------------------------------------

NetworkSegmenter::NetworkSegmenter(const std::string& model_config) {
  core::ConfigReader reader = core::ConfigReader::from_file(model_config);
  std::string model_file;
  int width = 0;
  int height = 0;
  std::string input;
  std::string output;
  double miou = 0.0;
  double f1 = 0.0;
  reader.require("model_file", model_file);
  reader.require("input_width_px", width, core::in_range(8, 4096));
  reader.require("input_height_px", height, core::in_range(8, 4096));
  reader.read("input", input, core::one_of({"rgb_0_255"}));
  reader.read("output", output, core::one_of({"logits"}));
  reader.read("heldout_miou", miou);
  reader.read("heldout_obstacle_f1", f1);
  reader.finish();
  input_size_ = cv::Size(width, height);
  const std::filesystem::path path = std::filesystem::path(model_config).parent_path() / model_file;
  net_ = cv::dnn::readNetFromONNX(path.string());
  if (net_.empty()) throw std::runtime_error("cannot load the network " + path.string());
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

cv::Mat NetworkSegmenter::segment(const cv::Mat& rgb) {
  if (rgb.size() == input_size_) {
    resized_ = rgb;
  } else {
    cv::resize(rgb, resized_, input_size_, 0, 0, cv::INTER_AREA);
  }
  // RGB in 0..255 as N x 3 x H x W float: the graph normalises.
  cv::dnn::blobFromImage(resized_, blob_, 1.0, cv::Size(), cv::Scalar(), false, false, CV_32F);
  net_.setInput(blob_);
  const cv::Mat out = net_.forward();  // 1 x 2 x H x W
  if (out.dims != 4 || out.size[1] != 2 || out.size[2] != input_size_.height || out.size[3] != input_size_.width) {
    throw std::runtime_error("the network's output is not 1 x 2 x H x W at its input size");
  }
  const cv::Mat water(input_size_, CV_32F, const_cast<float*>(out.ptr<float>(0, 0)));
  const cv::Mat obstacle(input_size_, CV_32F, const_cast<float*>(out.ptr<float>(0, 1)));
  cv::Mat mask;
  cv::compare(obstacle, water, mask, cv::CMP_GT);  // 255 where obstacle
  mask &= 1;
  return mask;
}

// --- the classical baseline ----------------------------------------------------

namespace {

constexpr int kFeatures = 4;

}  // namespace

cv::Mat classical_features(const ClassicalModel& m, const cv::Mat& rgb) {
  cv::Mat small;
  const cv::Size size(std::max(1, static_cast<int>(std::lround(rgb.cols * m.scale))),
                      std::max(1, static_cast<int>(std::lround(rgb.rows * m.scale))));
  cv::resize(rgb, small, size, 0, 0, cv::INTER_AREA);
  cv::Mat lab8;
  cv::cvtColor(small, lab8, cv::COLOR_RGB2Lab);
  cv::Mat lab;
  lab8.convertTo(lab, CV_32F);
  std::vector<cv::Mat> ch;
  cv::split(lab, ch);
  // Local contrast: the standard deviation of L over a window.
  cv::Mat mean, mean_sq;
  const cv::Size win(m.contrast_window_px, m.contrast_window_px);
  cv::boxFilter(ch[0], mean, CV_32F, win, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::boxFilter(ch[0].mul(ch[0]), mean_sq, CV_32F, win, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::Mat var = mean_sq - mean.mul(mean);
  cv::Mat contrast;
  cv::sqrt(cv::max(var, 0.0), contrast);
  ch.push_back(contrast);
  cv::Mat features;
  cv::merge(ch, features);
  return features;
}

ClassicalModel fit_classical_model(const std::vector<cv::Mat>& rgbs, const std::vector<cv::Mat>& labels, double scale,
                                   int contrast_window_px) {
  ClassicalModel m;
  m.scale = scale;
  m.contrast_window_px = contrast_window_px;
  Eigen::Vector4d sum[2] = {Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero()};
  Eigen::Matrix4d sum_sq[2] = {Eigen::Matrix4d::Zero(), Eigen::Matrix4d::Zero()};
  double count[2] = {0.0, 0.0};
  for (std::size_t i = 0; i < rgbs.size(); ++i) {
    const cv::Mat f = classical_features(m, rgbs[i]);
    cv::Mat label;
    cv::resize(labels[i], label, f.size(), 0, 0, cv::INTER_NEAREST);
    for (int r = 0; r < f.rows; ++r) {
      const cv::Vec4f* fr = f.ptr<cv::Vec4f>(r);
      const std::uint8_t* lr = label.ptr<std::uint8_t>(r);
      for (int c = 0; c < f.cols; ++c) {
        const int k = lr[c] != 0 ? 1 : 0;
        const Eigen::Vector4d v(fr[c][0], fr[c][1], fr[c][2], fr[c][3]);
        sum[k] += v;
        sum_sq[k] += v * v.transpose();
        count[k] += 1.0;
      }
    }
  }
  const double total = count[0] + count[1];
  for (int k = 0; k < 2; ++k) {
    if (count[k] < 2.0) throw std::invalid_argument("fit_classical_model: a class has no pixels");
    const Eigen::Vector4d mu = sum[k] / count[k];
    Eigen::Matrix4d cov = sum_sq[k] / count[k] - mu * mu.transpose();
    cov += 1e-3 * Eigen::Matrix4d::Identity();
    const Eigen::Matrix4d inv = cov.inverse();
    for (int a = 0; a < kFeatures; ++a) {
      m.mean[k][a] = mu[a];
      for (int b = 0; b < kFeatures; ++b) m.inverse_covariance[k][a][b] = inv(a, b);
    }
    m.log_normaliser[k] = -0.5 * std::log(cov.determinant()) + std::log(count[k] / total);
  }
  return m;
}

cv::Size ClassicalSegmenter::working_size(const cv::Size& image) const {
  return cv::Size(std::max(1, static_cast<int>(std::lround(image.width * model_.scale))),
                  std::max(1, static_cast<int>(std::lround(image.height * model_.scale))));
}

cv::Mat ClassicalSegmenter::segment(const cv::Mat& rgb) {
  const cv::Mat f = classical_features(model_, rgb);
  cv::Mat mask(f.size(), CV_8UC1);
  for (int r = 0; r < f.rows; ++r) {
    const cv::Vec4f* fr = f.ptr<cv::Vec4f>(r);
    std::uint8_t* mr = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < f.cols; ++c) {
      double score[2];
      for (int k = 0; k < 2; ++k) {
        double d[kFeatures];
        for (int a = 0; a < kFeatures; ++a) d[a] = fr[c][a] - model_.mean[k][a];
        double q = 0.0;
        for (int a = 0; a < kFeatures; ++a) {
          for (int b = 0; b < kFeatures; ++b) q += d[a] * model_.inverse_covariance[k][a][b] * d[b];
        }
        score[k] = -0.5 * q + model_.log_normaliser[k];
      }
      mr[c] = score[1] > score[0] ? 1 : 0;
    }
  }
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  return mask;
}

void save_classical_model(const ClassicalModel& m, const std::string& path) {
  std::ofstream out(path);
  out << std::setprecision(10);
  out << "# The classical segmenter's Gaussians (written by tools/fit_classical_segmenter).\n";
  out << "# Features: CIE Lab (OpenCV 8-bit scale) and the local standard deviation of L.\n";
  out << "scale: " << m.scale << "\ncontrast_window_px: " << m.contrast_window_px << "\n";
  const char* names[2] = {"water", "obstacle"};
  for (int k = 0; k < 2; ++k) {
    out << names[k] << ":\n  mean: [";
    for (int a = 0; a < kFeatures; ++a) out << (a ? ", " : "") << m.mean[k][a];
    out << "]\n  inverse_covariance: [";
    for (int a = 0; a < kFeatures; ++a) {
      for (int b = 0; b < kFeatures; ++b) out << (a || b ? ", " : "") << m.inverse_covariance[k][a][b];
    }
    out << "]\n  log_normaliser: " << m.log_normaliser[k] << "\n";
  }
}

ClassicalModel load_classical_model(const std::string& path) {
  core::ConfigReader reader = core::ConfigReader::from_file(path);
  return read_classical_model(reader);
}

ClassicalModel read_classical_model(core::ConfigReader& reader) {
  ClassicalModel m;
  reader.require("scale", m.scale, core::in_range(0.05, 1.0));
  reader.require("contrast_window_px", m.contrast_window_px, core::in_range(3, 31));
  const char* names[2] = {"water", "obstacle"};
  for (int k = 0; k < 2; ++k) {
    core::ConfigReader s = reader.section(names[k]);
    std::vector<double> mean, inv;
    s.require("mean", mean);
    s.require("inverse_covariance", inv);
    s.require("log_normaliser", m.log_normaliser[k]);
    if (mean.size() != kFeatures) s.fail("mean", "4 numbers");
    if (inv.size() != kFeatures * kFeatures) s.fail("inverse_covariance", "16 numbers");
    for (int a = 0; a < kFeatures; ++a) {
      m.mean[k][a] = mean[static_cast<std::size_t>(a)];
      for (int b = 0; b < kFeatures; ++b) m.inverse_covariance[k][a][b] = inv[static_cast<std::size_t>(a * 4 + b)];
    }
  }
  reader.finish();
  return m;
}

// --- the factory ----------------------------------------------------------------

std::unique_ptr<Segmenter> make_segmenter(const SegmenterConfig& config, std::string* note) {
  cv::setNumThreads(config.threads);
  auto say = [note](const std::string& s) {
    if (note != nullptr) *note = s;
  };
  auto classical = [&]() -> std::unique_ptr<Segmenter> {
    if (config.classical_config.empty() || !std::filesystem::exists(config.classical_config)) {
      return std::make_unique<ClassicalSegmenter>();
    }
    return std::make_unique<ClassicalSegmenter>(load_classical_model(config.classical_config));
  };
  if (config.kind == "classical") {
    say("classical baseline (asked for)");
    return classical();
  }
  const bool have_model = !config.model_config.empty() && std::filesystem::exists(config.model_config);
  if (config.kind == "network" || (config.kind == "auto" && have_model)) {
    if (!have_model) throw std::runtime_error("no network model config at '" + config.model_config + "'");
    say("network " + config.model_config);
    return std::make_unique<NetworkSegmenter>(config.model_config);
  }
  if (config.kind != "auto") throw std::runtime_error("unknown segmenter kind '" + config.kind + "'");
  say("no network model at '" + config.model_config + "': classical baseline");
  return classical();
}

}  // namespace tandem::uav
