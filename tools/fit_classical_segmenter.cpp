// fit_classical_segmenter: fits the classical baseline segmenter (a Gaussian
// per class over colour and texture, uav_node/perception/segmenter.hpp) to a
// rendered training set and writes its parameters.
//   fit_classical_segmenter --data DIR/train --out models/classical_segmenter.yaml
// (the build embeds that file as the segmenter's built-in parameters).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "uav_node/perception/segmenter.hpp"

int main(int argc, char** argv) {
  std::string data;
  std::string out;
  int every = 4;
  CLI::App app{"fit_classical_segmenter: fits the classical baseline to labelled images"};
  app.add_option("--data", data, "folder with images/ and labels/")->required()->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "the parameters (yaml)")->required();
  app.add_option("--every", every, "use every n-th frame")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(fs::path(data) / "images")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::vector<cv::Mat> rgbs, labels;
  for (std::size_t i = 0; i < names.size(); i += static_cast<std::size_t>(every)) {
    cv::Mat bgr = cv::imread((fs::path(data) / "images" / names[i]).string(), cv::IMREAD_COLOR);
    cv::Mat label = cv::imread((fs::path(data) / "labels" / names[i]).string(), cv::IMREAD_GRAYSCALE);
    if (bgr.empty() || label.empty()) continue;
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    rgbs.push_back(rgb);
    labels.push_back(label);
  }
  const tandem::uav::ClassicalModel m = tandem::uav::fit_classical_model(rgbs, labels);
  tandem::uav::save_classical_model(m, out);
  std::printf("fitted on %zu frames: wrote %s\n", rgbs.size(), out.c_str());
  return 0;
}
