// libFuzzer target for recorded flights (make fuzz): the input is a bag file (the seeds,
// corpus_bag/, are small valid bags written by make_bag_seeds with the rosbag C++ API:
// uncompressed, bz2 and lz4 chunks), opened with rosbag::Bag and read through a
// rosbag::View over every message, as sonar_calibrate and the bag evaluator read flights;
// every message of a type we record is instantiated (our pole_quad messages and the
// sensor_msgs / geometry_msgs / nav_msgs ones). Exceptions from rosbag and from message
// deserialisation are the clear rejection of a corrupted bag; a crash, an ASan or UBSan
// report, or an exception of another type is a finding. rosbag_storage is Debian's build,
// not instrumented: libFuzzer's coverage is the harness's own (what was reached: bag opened,
// which types instantiated, which exceptions, and bag::checkBagBytes, which is instrumented).
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/exception.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/String.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/bag/bag_file_check.h"

// A vehicle computer's memory, as the allocator sees it: a request beyond 1 GB throws
// std::bad_alloc, as the system allocator does when memory is exhausted. (ASan's own operator
// new reports out-of-memory instead of throwing, which would hide whether readers handle it.)
constexpr std::size_t kMaxAllocationBytes = std::size_t(1) << 30;
void* operator new(std::size_t n) {
  void* p = n <= kMaxAllocationBytes ? std::malloc(n ? n : 1) : nullptr;
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// The uninstrumented ROS libraries may still pair ASan's new with this delete: both end in
// malloc/free, so the pairing is sound; ASan's mismatch report would be a false alarm.
extern "C" const char* __asan_default_options() { return "alloc_dealloc_mismatch=0"; }

namespace {

void fail(const char* what) {
  std::fprintf(stderr, "fuzz_bag: invariant violated: %s\n", what);
  std::abort();
}

// Instantiates m as T if it is one; checks what every reader relies on.
template <typename T>
bool read(const rosbag::MessageInstance& m, std::uint64_t* count) {
  if (!m.isType<T>()) return false;
  boost::shared_ptr<T> msg = m.instantiate<T>();
  if (!msg) fail("isType<T>() but instantiate<T>() returned null");
  ++*count;
  return true;
}

// The bag as a file without touching the disk: rosbag opens a path, so give it the memfd's.
class MemoryFile {
 public:
  MemoryFile(const uint8_t* data, size_t size) {
    fd_ = memfd_create("fuzz_bag", 0);
    if (fd_ < 0) fail("memfd_create");
    size_t done = 0;
    while (done < size) {
      const ssize_t n = write(fd_, data + done, size - done);
      if (n <= 0) fail("write to memfd");
      done += static_cast<size_t>(n);
    }
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  ~MemoryFile() { close(fd_); }
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // FINDING (upstream, rosbag_storage 1.15 / cpp_common): ros::Header::parse trusts a record
  // header's field lengths and reads past the record (heap overflow within 7 executions;
  // test/fuzz/findings/bag_header_field_overflow.bag). Our readers must run
  // bag::checkBagBytes/checkBagFile first, as here; what it lets through is fuzzed below.
  // The same goes for index offsets into compressed chunks (a SEGV reading a corrupted lz4
  // chunk: findings/bag_message_offset_segv.bag), which the check cannot see without
  // decompressing: it refuses compressed chunks by default, as our readers should.
  std::string why;
  if (!pole_quad::bag::checkBagBytes(data, size, &why)) {
    if (why.empty()) fail("bag check refused without saying why");
    return 0;
  }
  MemoryFile file(data, size);
  rosbag::Bag bag;
  try {
    bag.open(file.path(), rosbag::bagmode::Read);
  } catch (const rosbag::BagException&) {
    return 0;  // not a bag, or its header/index is unreadable: refused at open
  } catch (const std::runtime_error&) {
    // FINDING (upstream, rostime): an index record's time beyond 32-bit seconds throws
    // std::runtime_error ("Time is out of dual 32-bit range") from Bag::open, not a
    // BagException (test/fuzz/findings/bag_index_time_out_of_range.bag). Readers must catch it.
    return 0;
  }
  std::uint64_t messages = 0, known = 0;
  try {
    rosbag::View view(bag);
    for (const rosbag::ConnectionInfo* c : view.getConnections()) {
      if (c == nullptr) fail("null connection");
      (void)c->topic.size();
    }
    const ros::Time begin = view.getBeginTime(), end = view.getEndTime();
    (void)begin;
    (void)end;
    for (const rosbag::MessageInstance& m : view) {
      ++messages;
      (void)m.getTopic();
      (void)m.getTime();
      const std::string& type = m.getDataType();
      (void)type;
      read<sensor_msgs::Image>(m, &known) || read<sensor_msgs::CameraInfo>(m, &known) ||
          read<sensor_msgs::Imu>(m, &known) || read<sensor_msgs::Range>(m, &known) ||
          read<sensor_msgs::BatteryState>(m, &known) ||
          read<geometry_msgs::TransformStamped>(m, &known) ||
          read<geometry_msgs::PointStamped>(m, &known) || read<nav_msgs::Odometry>(m, &known) ||
          read<std_msgs::String>(m, &known) || read<pole_quad::PoleLines>(m, &known) ||
          read<pole_quad::FilterState>(m, &known) ||
          read<pole_quad::AttitudeThrustCommand>(m, &known);
    }
    // A second, filtered view over the same bag (the evaluator reads topic by topic).
    rosbag::View imu_only(bag, rosbag::TopicQuery("mikrokopter/imu"));
    for (const rosbag::MessageInstance& m : imu_only) read<sensor_msgs::Imu>(m, &known);
  } catch (const rosbag::BagException&) {
    // corrupted chunk, record or index found while reading
  } catch (const ros::Exception&) {
    // ros::serialization::StreamOverrunException: a message shorter than its type says
  } catch (const std::runtime_error&) {
    // a time out of 32-bit range in a record read while iterating (see the open above)
  } catch (const std::bad_alloc&) {
    // FINDING (upstream, roscpp_serialization): a vector's element count is resized to before
    // it is checked against the message's bytes, so a corrupted count allocates up to 4 G
    // elements (132 GB for FilterState::names: test/fuzz/findings/
    // bag_message_vector_length_132GB.bag). Readers must catch std::bad_alloc too; with
    // overcommit the allocation may instead succeed and exhaust memory.
  }
  if (known > 2 * messages) fail("more instantiations than messages");
  static const bool verbose = std::getenv("FUZZ_VERBOSE") != nullptr;  // seed checking
  if (verbose)
    std::fprintf(stderr, "%llu messages, %llu instantiated\n",
                 static_cast<unsigned long long>(messages), static_cast<unsigned long long>(known));
  return 0;
}
