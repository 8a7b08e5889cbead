// fit_classical_segmenter: fits the classical baseline segmenter (a Gaussian
// per class over colour and texture, uav_node/perception/segmenter.hpp) to a
// rendered training set and writes its parameters.
//   fit_classical_segmenter --data DIR/train --out models/classical_segmenter.yaml [--cpp FILE]
// --cpp also writes them as the C++ of default_classical_model().
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "uav_node/perception/segmenter.hpp"

int main(int argc, char** argv) {
  std::string data;
  std::string out;
  std::string cpp;
  int every = 4;
  CLI::App app{"fit_classical_segmenter: fits the classical baseline to labelled images"};
  app.add_option("--data", data, "folder with images/ and labels/")->required()->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "the parameters (yaml)")->required();
  app.add_option("--cpp", cpp, "also write default_classical_model() as C++");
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
  if (!cpp.empty()) {
    std::ofstream f(cpp);
    f << std::setprecision(10);
    f << "// The classical segmenter's built-in parameters: written by\n"
         "// tools/fit_classical_segmenter (tools/train_segmenter.sh) from the\n"
         "// rendered training set, the same as models/classical_segmenter.yaml.\n"
         "#include \"uav_node/perception/segmenter.hpp\"\n\nnamespace tandem::uav {\n\n"
         "ClassicalModel default_classical_model() {\n  ClassicalModel m;\n";
    f << "  m.scale = " << m.scale << ";\n  m.contrast_window_px = " << m.contrast_window_px << ";\n";
    for (int k = 0; k < 2; ++k) {
      for (int a = 0; a < 4; ++a) f << "  m.mean[" << k << "][" << a << "] = " << m.mean[k][a] << ";\n";
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
          f << "  m.inverse_covariance[" << k << "][" << a << "][" << b << "] = " << m.inverse_covariance[k][a][b]
            << ";\n";
        }
      }
      f << "  m.log_normaliser[" << k << "] = " << m.log_normaliser[k] << ";\n";
    }
    f << "  return m;\n}\n\n}  // namespace tandem::uav\n";
  }
  return 0;
}
