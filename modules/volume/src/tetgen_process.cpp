// Runs TetGen in a forked child process and brings its result back through a pipe, turning
// TetGen's errors, aborts, crashes and hangs into anatomesh::Error.
//
// Why a child process: Debian's libtet keeps TetGen's asserts (coplanar input aborts the
// process) and crossing facets make it double-free in its cleanup; neither can be caught.
// The child runs TetGen, writes the mesh to a pipe in the simple binary format below and
// _exit()s; the parent reads, waits and interprets how the child ended.  The child's
// stdout and stderr go to a second pipe so that TetGen's last words (an assertion, an
// error message) can be quoted in the Error.
//
// Result format (native byte order; parent and child are the same binary):
//   u32 magic 'ATG1', u32 kind
//   kind 0 (mesh): u64 n, n×3 f64 points; u64 n, n×4 u32 tetrahedra; u64 n, n×i32 regions;
//                  u64 n, n×3 u32 boundary faces; u64 n, n×i32 face markers; u32 magic again
//   kind 1 (TetGen threw its error code): i32 code
//   kind 2 (a C++ exception): u64 n, n chars of what()
#include "tetgen_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <tetgen.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "anatomesh/core/error.h"

namespace anatomesh::volume_detail {
namespace {

constexpr std::uint32_t kMagic = 0x31475441;  // "ATG1"
enum ResultKind : std::uint32_t { kMesh = 0, kTetGenCode = 1, kException = 2 };
// Exit codes of the child after it wrote a complete record.
constexpr int kChildSucceeded = 0;
constexpr int kChildReportedError = 101;
constexpr int kChildCouldNotWrite = 102;
// Enough of TetGen's output to show the assertion or error message that ended it.
constexpr std::size_t kOutputTailBytes = 4096;

// ----- boundary conversions: the only place that knows tetgenio's layout -----------------

// Points, numbered from 0, into an empty tetgenio (which frees them).
void points_to_tetgenio(const std::vector<Vector3>& points, tetgenio& io) {
  io.firstnumber = 0;
  io.numberofpoints = static_cast<int>(points.size());
  io.pointlist = new REAL[3 * points.size()];
  for (std::size_t i = 0; i < points.size(); ++i) {
    io.pointlist[3 * i] = points[i].x;
    io.pointlist[3 * i + 1] = points[i].y;
    io.pointlist[3 * i + 2] = points[i].z;
  }
}

void to_tetgenio(const TetGenInput& input, tetgenio& io) {
  points_to_tetgenio(input.points, io);
  // One facet of one triangular polygon per triangle; the marker carries the label to
  // TetGen's output faces.
  io.numberoffacets = static_cast<int>(input.triangles.size());
  io.facetlist = new tetgenio::facet[input.triangles.size()];
  io.facetmarkerlist = new int[input.triangles.size()];
  for (std::size_t t = 0; t < input.triangles.size(); ++t) {
    tetgenio::facet& facet = io.facetlist[t];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) facet.polygonlist[0].vertexlist[k] = static_cast<int>(input.triangles[t][k]);
    io.facetmarkerlist[t] = input.triangle_labels[t];
  }
  if (!input.point_sizes.empty()) {
    io.numberofpointmtrs = 1;
    io.pointmtrlist = new REAL[input.point_sizes.size()];
    std::copy(input.point_sizes.begin(), input.point_sizes.end(), io.pointmtrlist);
  }
  // No region list: with -A TetGen then numbers every enclosed subdomain itself (1, 2,
  // ...).  Seeds would not do: several seeds in one subdomain split it arbitrarily (each
  // later seed keeps little more than the tetrahedron it lies in), and a subdomain is
  // bounded by several labels as soon as a surface carries inlet / outlet / wall ids.
}

// The background mesh of -m: points, tetrahedra and one size per point.
void background_to_tetgenio(const TetGenBackground& background, tetgenio& io) {
  const TetMesh& mesh = *background.mesh;
  points_to_tetgenio(mesh.points, io);
  io.numberofcorners = 4;
  io.numberoftetrahedra = static_cast<int>(mesh.tetrahedra.size());
  io.tetrahedronlist = new int[4 * mesh.tetrahedra.size()];
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    for (int k = 0; k < 4; ++k) io.tetrahedronlist[4 * t + k] = static_cast<int>(mesh.tetrahedra[t][k]);
  }
  io.numberofpointmtrs = 1;
  io.pointmtrlist = new REAL[mesh.points.size()];
  std::copy(background.sizes->begin(), background.sizes->end(), io.pointmtrlist);
}

// Copies TetGen's output as it is (indices rebased to 0).  Runs in the child, so it
// reports problems by throwing, which the child turns into a kException record.
TetMesh from_tetgenio(const tetgenio& io) {
  TetMesh mesh;
  const int base = io.firstnumber;
  const auto point_count = static_cast<std::size_t>(std::max(io.numberofpoints, 0));
  auto index = [&](int value, const char* what) {
    const long rebased = static_cast<long>(value) - base;
    if (rebased < 0 || static_cast<std::size_t>(rebased) >= point_count) {
      throw std::runtime_error(std::string("TetGen output ") + what + " references point " + std::to_string(value) +
                               " of " + std::to_string(point_count));
    }
    return static_cast<std::uint32_t>(rebased);
  };
  mesh.points.resize(point_count);
  for (std::size_t i = 0; i < point_count; ++i) {
    mesh.points[i] = {io.pointlist[3 * i], io.pointlist[3 * i + 1], io.pointlist[3 * i + 2]};
  }
  const auto tetrahedron_count = static_cast<std::size_t>(std::max(io.numberoftetrahedra, 0));
  const int corners = io.numberofcorners;  // 4, or 10 for second order output
  mesh.tetrahedra.resize(tetrahedron_count);
  mesh.region_labels.assign(tetrahedron_count, 0);
  for (std::size_t t = 0; t < tetrahedron_count; ++t) {
    for (int k = 0; k < 4; ++k) mesh.tetrahedra[t][k] = index(io.tetrahedronlist[corners * t + k], "tetrahedron");
    if (io.numberoftetrahedronattributes > 0 && io.tetrahedronattributelist != nullptr) {
      mesh.region_labels[t] =
          static_cast<std::int32_t>(std::lround(io.tetrahedronattributelist[io.numberoftetrahedronattributes * t]));
    }
  }
  const auto face_count = static_cast<std::size_t>(std::max(io.numberoftrifaces, 0));
  mesh.boundary_triangles.resize(face_count);
  mesh.boundary_labels.assign(face_count, 0);
  for (std::size_t f = 0; f < face_count; ++f) {
    for (int k = 0; k < 3; ++k) mesh.boundary_triangles[f][k] = index(io.trifacelist[3 * f + k], "face");
    if (io.trifacemarkerlist != nullptr) mesh.boundary_labels[f] = io.trifacemarkerlist[f];
  }
  return mesh;
}

// ----- pipe helpers ---------------------------------------------------------------------

bool write_all(int fd, const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t written = ::write(fd, bytes, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    bytes += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}

template <class T>
bool write_value(int fd, const T& value) {
  return write_all(fd, &value, sizeof(T));
}

template <class T>
bool write_column(int fd, const std::vector<T>& column) {
  const std::uint64_t count = column.size();
  return write_value(fd, count) && write_all(fd, column.data(), column.size() * sizeof(T));
}

bool write_mesh(int fd, const TetMesh& mesh) {
  return write_value(fd, kMagic) && write_value(fd, std::uint32_t{kMesh}) && write_column(fd, mesh.points) &&
         write_column(fd, mesh.tetrahedra) && write_column(fd, mesh.region_labels) &&
         write_column(fd, mesh.boundary_triangles) && write_column(fd, mesh.boundary_labels) &&
         write_value(fd, kMagic);
}

// Reads the result record, with bounds checks: a child that died mid-write leaves a
// truncated record, which is reported, not trusted.
class RecordReader {
 public:
  explicit RecordReader(const std::vector<char>& bytes) : bytes_(bytes) {}
  template <class T>
  bool read(T& value) {
    if (bytes_.size() - offset_ < sizeof(T)) return false;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return true;
  }
  template <class T>
  bool read_column(std::vector<T>& column) {
    std::uint64_t count = 0;
    if (!read(count) || count > (bytes_.size() - offset_) / sizeof(T)) return false;
    column.resize(count);
    std::memcpy(column.data(), bytes_.data() + offset_, count * sizeof(T));
    offset_ += count * sizeof(T);
    return true;
  }
  bool at_end() const { return offset_ == bytes_.size(); }

 private:
  const std::vector<char>& bytes_;
  std::size_t offset_ = 0;
};

// ----- the child ------------------------------------------------------------------------

[[noreturn]] void run_child(tetgenio& in, tetgenio* background, std::string switches, int result_fd, int output_fd,
                            pid_t parent) {
  // Die with the parent, and let crashes be crashes (an inherited handler could hide them).
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(kChildCouldNotWrite);
  for (int signal_number : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGPIPE}) ::signal(signal_number, SIG_DFL);
  ::dup2(output_fd, STDOUT_FILENO);
  ::dup2(output_fd, STDERR_FILENO);
  ::close(output_fd);
  // Unbuffered, so that what TetGen printed before an abort reaches the parent.
  std::setvbuf(stdout, nullptr, _IONBF, 0);
  std::setvbuf(stderr, nullptr, _IONBF, 0);

  bool written = false;
  int exit_code = kChildReportedError;
  try {
    // Never destroyed: the child _exit()s right after writing, and TetGen's own cleanup
    // is where crossing facets crash it.
    auto* out = new tetgenio;
    tetrahedralize(switches.data(), &in, out, nullptr, background);
    const TetMesh mesh = from_tetgenio(*out);
    written = write_mesh(result_fd, mesh);
    exit_code = kChildSucceeded;
  } catch (int code) {
    written = write_value(result_fd, kMagic) && write_value(result_fd, std::uint32_t{kTetGenCode}) &&
              write_value(result_fd, static_cast<std::int32_t>(code));
  } catch (const std::exception& exception) {
    const std::string what = exception.what();
    const std::uint64_t length = what.size();
    written = write_value(result_fd, kMagic) && write_value(result_fd, std::uint32_t{kException}) &&
              write_value(result_fd, length) && write_all(result_fd, what.data(), what.size());
  } catch (...) {
    const std::string what = "an exception that is not a std::exception";
    const std::uint64_t length = what.size();
    written = write_value(result_fd, kMagic) && write_value(result_fd, std::uint32_t{kException}) &&
              write_value(result_fd, length) && write_all(result_fd, what.data(), what.size());
  }
  ::_exit(written ? exit_code : kChildCouldNotWrite);
}

// ----- the parent -----------------------------------------------------------------------

// Owns a pipe's two ends.
struct Pipe {
  int read_end = -1, write_end = -1;
  Pipe() {
    int ends[2];
    if (::pipe2(ends, O_CLOEXEC) != 0) throw Error(std::string("could not create a pipe for TetGen: ") + std::strerror(errno));
    read_end = ends[0];
    write_end = ends[1];
  }
  ~Pipe() {
    close_read();
    close_write();
  }
  Pipe(const Pipe&) = delete;
  Pipe& operator=(const Pipe&) = delete;
  void close_read() {
    if (read_end >= 0) ::close(read_end);
    read_end = -1;
  }
  void close_write() {
    if (write_end >= 0) ::close(write_end);
    write_end = -1;
  }
};

// Kills and reaps the child if the parent leaves early (timeout, exception).
struct ChildGuard {
  pid_t pid = -1;
  ~ChildGuard() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }
  int wait() {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
      if (errno != EINTR) throw Error(std::string("could not wait for the TetGen process: ") + std::strerror(errno));
    }
    pid = -1;
    return status;
  }
};

std::string signal_description(int signal_number) {
  const char* abbreviation = ::sigabbrev_np(signal_number);
  const char* text = ::strsignal(signal_number);
  std::string description = abbreviation ? std::string("SIG") + abbreviation : "signal " + std::to_string(signal_number);
  if (text) description += std::string(" (") + text + ")";
  return description;
}

// TetGen 1.5's terminatetetgen() codes.
std::string tetgen_code_description(int code) {
  switch (code) {
    case 1: return "out of memory";
    case 2: return "an internal error";
    case 3: return "a self-intersection of the input surface";
    case 4: return "a very small input feature (an edge or facet below TetGen's tolerance)";
    case 5: return "two very close input facets";
    case 10: return "an input error";
    default: return "error code " + std::to_string(code);
  }
}

// The tail of TetGen's console output, on one line, for quoting.
std::string quote_output(const std::string& output) {
  std::string text = output;
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (text.empty()) return "";
  for (char& c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  if (text.size() > 600) text = "..." + text.substr(text.size() - 600);
  return "; TetGen's last output: \"" + text + "\"";
}

}  // namespace

TetMesh run_tetgen(const TetGenInput& input, const std::string& switches, double timeout_seconds,
                   const TetGenBackground& background) {
  if (input.points.size() > static_cast<std::size_t>(INT_MAX / 3) ||
      input.triangles.size() > static_cast<std::size_t>(INT_MAX / 3)) {
    throw Error("surface too large for TetGen: " + std::to_string(input.points.size()) + " points and " +
                std::to_string(input.triangles.size()) + " triangles (TetGen counts with int)");
  }
  const std::string who = "TetGen (switches \"" + switches + "\", " + std::to_string(input.triangles.size()) +
                          " surface triangles)";
  tetgenio in;
  to_tetgenio(input, in);
  tetgenio background_io;
  const bool has_background = background.mesh != nullptr && background.sizes != nullptr;
  if (has_background) {
    if (background.sizes->size() != background.mesh->points.size() ||
        background.mesh->points.size() > static_cast<std::size_t>(INT_MAX / 3) ||
        background.mesh->tetrahedra.size() > static_cast<std::size_t>(INT_MAX / 4)) {
      throw Error(who + ": background mesh with " + std::to_string(background.mesh->points.size()) + " points, " +
                  std::to_string(background.sizes->size()) + " sizes and " +
                  std::to_string(background.mesh->tetrahedra.size()) + " tetrahedra cannot be given to TetGen");
    }
    background_to_tetgenio(background, background_io);
  }

  Pipe result, output;
  // Whatever the parent has buffered would otherwise be written twice (by both processes).
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t parent = ::getpid();
  ChildGuard child;
  child.pid = ::fork();
  if (child.pid < 0) throw Error(who + ": could not start a process for TetGen: " + std::strerror(errno));
  if (child.pid == 0) {
    ::close(result.read_end);
    ::close(output.read_end);
    run_child(in, has_background ? &background_io : nullptr, switches, result.write_end, output.write_end, parent);
  }
  result.close_write();
  output.close_write();

  // Read both pipes until the child closes them (by exiting), or until the deadline.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
  std::vector<char> record;
  std::string console;
  pollfd descriptors[2] = {{result.read_end, POLLIN, 0}, {output.read_end, POLLIN, 0}};
  std::vector<char> buffer(1 << 16);
  int open_count = 2;
  while (open_count > 0) {
    const auto remaining = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (remaining.count() <= 0) {
      char seconds[32];
      std::snprintf(seconds, sizeof(seconds), "%g", timeout_seconds);
      throw Error(who + " did not finish within " + seconds + " s (the volume stage's timeout_seconds: volume.timeout_seconds, --timeout-seconds) and was killed" +
                  quote_output(console));
    }
    const int ready = ::poll(descriptors, 2, static_cast<int>(std::min<long long>(remaining.count() + 1, INT_MAX)));
    if (ready < 0) {
      if (errno == EINTR) continue;
      throw Error(who + ": waiting for TetGen's output failed: " + std::strerror(errno));
    }
    for (int d = 0; d < 2; ++d) {
      if (descriptors[d].fd < 0 || descriptors[d].revents == 0) continue;
      const ssize_t count = ::read(descriptors[d].fd, buffer.data(), buffer.size());
      if (count < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (count <= 0) {
        descriptors[d].fd = -1;
        --open_count;
        continue;
      }
      if (d == 0) {
        record.insert(record.end(), buffer.data(), buffer.data() + count);
      } else {
        console.append(buffer.data(), static_cast<std::size_t>(count));
        if (console.size() > 2 * kOutputTailBytes) console.erase(0, console.size() - kOutputTailBytes);
      }
    }
  }
  const int status = child.wait();

  if (WIFSIGNALED(status)) {
    throw TetGenAborted(who + " was killed by " + signal_description(WTERMSIG(status)) +
                " (TetGen aborts on an assertion or crashes on input it cannot handle, such as crossing or "
                "coplanar overlapping triangles)" + quote_output(console));
  }
  const int exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  RecordReader reader(record);
  std::uint32_t magic = 0, kind = 0;
  const bool has_header = reader.read(magic) && magic == kMagic && reader.read(kind);
  if (exit_code == kChildReportedError && has_header && kind == kTetGenCode) {
    std::int32_t code = 0;
    reader.read(code);
    throw Error(who + " stopped with " + tetgen_code_description(code) + quote_output(console));
  }
  if (exit_code == kChildReportedError && has_header && kind == kException) {
    std::uint64_t length = 0;
    std::string what;
    if (reader.read(length) && length <= record.size()) {
      what.resize(length);
      for (auto& c : what) reader.read(c);
    }
    throw Error(who + " failed: " + what + quote_output(console));
  }
  if (exit_code != kChildSucceeded) {
    const std::string reason = exit_code == kChildCouldNotWrite ? "could not send its result back"
                                                                 : "exited with status " + std::to_string(exit_code);
    throw Error(who + " " + reason + quote_output(console));
  }
  TetMesh mesh;
  std::uint32_t end_magic = 0;
  if (!has_header || kind != kMesh || !reader.read_column(mesh.points) || !reader.read_column(mesh.tetrahedra) ||
      !reader.read_column(mesh.region_labels) || !reader.read_column(mesh.boundary_triangles) ||
      !reader.read_column(mesh.boundary_labels) || !reader.read(end_magic) || end_magic != kMagic || !reader.at_end()) {
    throw Error(who + " returned a malformed result (" + std::to_string(record.size()) + " bytes)" + quote_output(console));
  }
  return mesh;
}

}  // namespace anatomesh::volume_detail
