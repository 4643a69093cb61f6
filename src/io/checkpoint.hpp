#pragma once
// Checkpoint files: a small binary container of named, sized sections.
//
//   BinaryWriter w(path);
//   w.begin_section("dem.particles");
//   w.vec(particles.x);  w.pod(particles.external_forces_active);
//   w.end_section();
//   w.commit();                       // header + body, written atomically
//
//   BinaryReader r(path);             // header checked here
//   r.begin_section("dem.particles");
//   r.vec(x);  r.pod(active);
//   r.end_section();                  // throws unless the section was read exactly
//
// File layout (docs/architecture.md): magic "DFMDEMCK", format version,
// endianness marker, sizeof(double/size_t/Vec3), the writer's dfmdem version,
// body size and FNV-1a checksum, then the body: sections of
// [name][u64 payload size][payload], nested freely. A vector is stored as
// [u64 count][u32 element size][bytes], a string as [u64 length][bytes], a POD
// as its bytes. Native byte order; a reader on another byte order refuses the
// file. Every read failure throws std::runtime_error "checkpoint <path>: ..."
// saying what was expected and what was found.
//
// Writers append sections of their own (coupled state, output offsets) with
// the same calls; readers can peek_section() / skip_section() for optional ones.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace dfmdem {

inline constexpr char kCheckpointMagic[8] = {'D', 'F', 'M', 'D', 'E', 'M', 'C', 'K'};
// 2: coupled state with resistance drag, fluid forces. 3: a suffusion run's
// erosion in its own section, the outputs' record naming each series.
inline constexpr std::uint32_t kCheckpointVersion = 6;  // 4: run.state keeps the first enclosed volume; 5: the run id;
                                                         // 6: run.state keeps the wall-stress sums since the last row

class BinaryWriter {
 public:
  // Nothing touches the file system before commit().
  explicit BinaryWriter(std::string path);

  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>, "pod(): trivially copyable types only");
    raw(&v, sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "vec(): trivially copyable element types only");
    pod(static_cast<std::uint64_t>(v.size()));
    pod(static_cast<std::uint32_t>(sizeof(T)));
    raw(v.data(), v.size() * sizeof(T));
  }
  void str(const std::string& s);

  void begin_section(const std::string& name);
  void end_section();  // closes the innermost open section

  // Writes header and body to the path atomically (temp file + rename).
  // Throws std::logic_error if a section is still open, std::runtime_error
  // naming the path on I/O failure.
  void commit();
  const std::string& path() const { return path_; }
  std::size_t body_size() const { return body_.size(); }

 private:
  void raw(const void* p, std::size_t n);
  std::string path_;
  std::string body_;
  std::vector<std::pair<std::string, std::size_t>> open_;  // name, offset of its size field
};

class BinaryReader {
 public:
  // Reads the whole file and checks the header (magic, version, byte order,
  // type sizes, body size, checksum).
  explicit BinaryReader(std::string path);

  template <class T>
  void pod(T& v) {
    static_assert(std::is_trivially_copyable_v<T>, "pod(): trivially copyable types only");
    raw(&v, sizeof(T), "a value");
  }
  template <class T>
  T get() {
    T v{};
    pod(v);
    return v;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "vec(): trivially copyable element types only");
    const std::uint64_t n = get<std::uint64_t>();
    const std::uint32_t size = get<std::uint32_t>();
    if (size != sizeof(T)) element_size_mismatch(sizeof(T), size);
    check_available(n, sizeof(T), "vector data");
    v.resize(n);
    raw(v.data(), n * sizeof(T), "vector data");
  }
  template <class T>
  std::vector<T> vec() {
    std::vector<T> v;
    vec(v);
    return v;
  }
  std::string str();

  // Throws unless the next section is called `name`.
  void begin_section(const std::string& name);
  // Throws unless the innermost section was read to its last byte.
  void end_section();
  // Name of the next section ("" at the end of the enclosing section / file).
  std::string peek_section();
  void skip_section();

  const std::string& path() const { return path_; }
  std::uint32_t format_version() const { return version_; }
  const std::string& written_by() const { return written_by_; }  // dfmdem version
  // Throws std::runtime_error "checkpoint <path>: <what>".
  [[noreturn]] void fail(const std::string& what) const;

 private:
  void raw(void* p, std::size_t n, const char* what);
  void check_available(std::uint64_t n, std::size_t size, const char* what);
  [[noreturn]] void element_size_mismatch(std::size_t expected, std::uint32_t found) const;
  std::size_t limit() const;  // end of the innermost open section (or of the body)
  std::string read_section_name();

  std::string path_;
  std::string data_;
  std::size_t pos_ = 0, body_begin_ = 0;
  std::uint32_t version_ = 0;
  std::string written_by_;
  std::vector<std::pair<std::string, std::size_t>> open_;  // name, end offset
};

// When a run writes checkpoints: every `every_steps` steps, and/or every
// `every_seconds` of wall time since the last one, and/or at the first
// checkpoint point after each whole multiple of `every_sim` simulated seconds
// (the same steps in every run of a scenario; 0: that trigger off).
struct CheckpointSchedule {
  std::uint64_t every_steps = 0;
  double every_seconds = 0;
  double every_sim = 0;
  std::uint64_t last_step = 0;  // step, wall time [s] and simulated time [s] of the last checkpoint (or the start)
  double last_wall = 0;
  double last_sim = 0;
  bool due(std::uint64_t step, double wall_seconds, double sim_time) const {
    return (every_steps > 0 && step >= last_step + every_steps) ||
           (every_seconds > 0 && wall_seconds >= last_wall + every_seconds) ||
           (every_sim > 0 && sim_slot(sim_time) > sim_slot(last_sim));
  }
  void written(std::uint64_t step, double wall_seconds, double sim_time) {
    last_step = step;
    last_wall = wall_seconds;
    last_sim = sim_time;
  }
  // Which interval of every_sim a time falls in (a step's rounding just below a multiple counts as reaching it).
  double sim_slot(double t) const { return std::floor(t / every_sim + 1e-9); }
};

// <run_dir>/checkpoints/step-<step, 12 digits>.ckpt (names sort by step).
std::string checkpoint_path(const std::string& run_dir, std::uint64_t step);
// The checkpoint of the largest step in <run_dir>/checkpoints, "" if none.
std::string latest_checkpoint(const std::string& run_dir);

}  // namespace dfmdem
