// LiveObsFeed: reads several receivers' observation streams at once, one
// thread per stream, so that a stalled stream never blocks the others. Each
// thread opens its source (ByteStream: followed file, FIFO or TCP), detects
// the format from the first bytes (RINEX 2/3, UBX, RTCM 3), runs the matching
// reader and queues every epoch with its arrival time and the ephemerides
// decoded on the way. The consumer pops items in arrival order. Sources of
// kind kImuCsv / kWheelCsv are sensor CSV streams instead (io/csv/imu_csv.h,
// wheel_csv.h, read row by row: `solve --live --imu`), queued as samples, and
// kHeadingCsv a heading stream in `solve`'s CSV (io/csv/heading_csv.h:
// `fuse --live`), queued as records.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "dualheading/io/csv/heading_csv.h"
#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/csv/wheel_csv.h"
#include "dualheading/io/diagnostics.h"
#include "dualheading/io/nav_data.h"
#include "dualheading/io/obs_epoch.h"
#include "dualheading/io/obs_source.h"
#include "dualheading/io/obs_source_factory.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/io/stream/byte_stream.h"

namespace dualheading::io {

class LiveObsFeed {
 public:
  using Clock = std::chrono::steady_clock;
  enum class SourceKind { kObservations, kImuCsv, kWheelCsv, kHeadingCsv };
  struct Options {
    // Per spec; specs beyond its size are observation streams.
    std::vector<SourceKind> kinds;
    ByteStream::Options stream;
    // RTCM 3 streams cannot be scanned ahead for the week: the time used to
    // date their epochs (see Rtcm3Reader); unset = the wall clock now.
    std::optional<GnssTime> rtcm_approximate_time;
    // What RINEX readers keep (RinexObsReader::SetFilter); default: all.
    RinexObsReader::Filter rinex_filter;
    // Bytes read at most to decide the format.
    std::size_t detect_bytes = 8192;
    // Items a source may have queued before its thread waits for the
    // consumer: bounds memory when a whole file is replayed faster than it
    // is solved; a real-time stream never gets near it.
    std::size_t max_queued_per_source = 256;
  };
  struct Item {
    enum class Kind { kEpoch, kImu, kWheel, kHeading, kEnd, kError };
    Kind kind = Kind::kEpoch;
    int source = 0;  // index into the specs
    ObsEpoch epoch;
    NavData nav;            // ephemerides decoded since this source's previous item
    ImuSample imu;          // kImu
    WheelSample wheel;      // kWheel
    HeadingRecord heading;  // kHeading
    Clock::time_point arrival;
    std::string error;  // kError: what failed (the stream then ends)
  };

  // Starts one thread per spec (see ByteStream::Open). Open and format
  // errors arrive as kError items.
  LiveObsFeed(const std::vector<std::string>& specs, const Options& options);
  ~LiveObsFeed();  // Stop() and join
  LiveObsFeed(const LiveObsFeed&) = delete;
  LiveObsFeed& operator=(const LiveObsFeed&) = delete;

  // Next item in arrival order, waiting until `deadline` at most; false on
  // timeout.
  bool Pop(Clock::time_point deadline, Item* item);
  // Ends every stream (blocked reads return within ~50 ms) and joins.
  void Stop();
  // After Stop(): each source's warnings and detected format.
  const WarningLog& warnings(int source) const { return sources_[source]->warnings; }
  ObsFormat format(int source) const { return sources_[source]->format; }

 private:
  struct Source {
    std::string spec;
    WarningLog warnings;
    ObsFormat format = ObsFormat::kUnknown;
    std::mutex mutex;  // guards `stream` being set (Cancel from Stop)
    std::unique_ptr<ByteStream> stream;
    std::unique_ptr<ObsSource> reader;  // reads `stream`, destroyed first
    std::thread thread;
  };
  void Run(int index);
  // A sensor CSV source's rows, until its end.
  void RunCsv(int index, SourceKind kind);
  void Push(Item item);

  Options options_;
  std::vector<std::unique_ptr<Source>> sources_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<Item> queue_;
  std::vector<std::size_t> queued_;  // per source
  bool stopping_ = false;
  bool joined_ = false;
};

}  // namespace dualheading::io
