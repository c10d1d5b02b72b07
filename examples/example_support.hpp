#pragma once
// Small helpers shared by the examples: the output folder, CSV writing, a pass/fail verdict.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include <Eigen/Geometry>

namespace example {

struct Args {
  std::filesystem::path out = "out";
  bool short_run = false;  // fewer points, for the test suite
  int reading = -1;  // --reading N: a reading of Figure 19's frames (examples/paper/figure19_study.hpp); -1: eq. 22
};

inline Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--short") == 0) {
      a.short_run = true;
    } else if (std::strcmp(argv[i], "--reading") == 0 && i + 1 < argc) {
      a.reading = std::atoi(argv[++i]);
    } else {
      a.out = argv[i];
    }
  }
  std::filesystem::create_directories(a.out);
  return a;
}

// A CSV file with a header line; closes itself.
class Csv {
 public:
  Csv(const std::filesystem::path& path, const char* header) : file_(std::fopen(path.string().c_str(), "w")) {
    if (file_ == nullptr) {
      std::perror(path.string().c_str());
      std::exit(2);
    }
    std::fprintf(file_, "%s\n", header);
  }
  ~Csv() { std::fclose(file_); }
  Csv(const Csv&) = delete;
  Csv& operator=(const Csv&) = delete;
  std::FILE* get() const { return file_; }

 private:
  std::FILE* file_;
};

// One frame per row: label, index, position, then the x, y and z axes (for drawing base and tip frames).
inline void write_frame(std::FILE* f, const std::string& label, int index, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d p = T.translation();
  std::fprintf(f, "%s,%d,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n", label.c_str(), index, p.x(),
               p.y(), p.z(), R(0, 0), R(1, 0), R(2, 0), R(0, 1), R(1, 1), R(2, 1), R(0, 2), R(1, 2), R(2, 2));
}
inline constexpr const char* kFrameHeader = "label,index,x,y,z,xx,xy,xz,yx,yy,yz,zx,zy,zz";

inline std::string sci(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", v);
  return text;
}

// Prints the verdict and gives the exit code: the example checks its own result.
inline int verdict(const char* name, bool ok, const std::string& detail) {
  std::printf("%s: %s (%s)\n", name, ok ? "OK" : "FAILED", detail.c_str());
  return ok ? 0 : 1;
}

}  // namespace example
