// LiveObsFeed: reader threads feeding one queue.
#include "dualheading/io/stream/live_obs_feed.h"

#include <chrono>

#include "dualheading/io/csv/csv_table.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/io/rtcm3/rtcm3_reader.h"
#include "dualheading/io/ubx/ubx_reader.h"

namespace dualheading::io {
namespace {

// GPST now from the system clock; only needs to be within days (RTCM weeks).
GnssTime WallClockGpst() {
  constexpr std::int64_t kGpsEpochUnix_s = 315964800;  // 1980-01-06
  constexpr std::int64_t kLeapSeconds2017_s = 18;
  const auto unix_s = std::chrono::duration_cast<std::chrono::seconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  return GnssTime::FromGpsSeconds(unix_s - kGpsEpochUnix_s + kLeapSeconds2017_s);
}

}  // namespace

LiveObsFeed::LiveObsFeed(const std::vector<std::string>& specs, const Options& options)
    : options_(options) {
  for (const auto& spec : specs) {
    sources_.push_back(std::make_unique<Source>());
    sources_.back()->spec = spec;
  }
  queued_.assign(sources_.size(), 0);
  for (std::size_t i = 0; i < sources_.size(); ++i)
    sources_[i]->thread = std::thread([this, i] { Run(static_cast<int>(i)); });
}

LiveObsFeed::~LiveObsFeed() { Stop(); }

void LiveObsFeed::Push(Item item) {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto k = static_cast<std::size_t>(item.source);
    space_.wait(lock, [&] {
      return stopping_ || item.kind == Item::Kind::kEnd || item.kind == Item::Kind::kError ||
             queued_[k] < options_.max_queued_per_source;
    });
    ++queued_[k];
    queue_.push_back(std::move(item));
  }
  ready_.notify_one();
}

bool LiveObsFeed::Pop(Clock::time_point deadline, Item* item) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!ready_.wait_until(lock, deadline, [this] { return !queue_.empty(); })) return false;
  *item = std::move(queue_.front());
  queue_.pop_front();
  --queued_[static_cast<std::size_t>(item->source)];
  space_.notify_all();
  return true;
}

void LiveObsFeed::Stop() {
  if (joined_) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  space_.notify_all();
  for (auto& s : sources_) {
    std::lock_guard<std::mutex> lock(s->mutex);
    if (s->stream) s->stream->Cancel();
  }
  for (auto& s : sources_)
    if (s->thread.joinable()) s->thread.join();
  joined_ = true;
}

void LiveObsFeed::Run(int index) {
  Source& s = *sources_[index];
  Item end;
  end.kind = Item::Kind::kEnd;
  end.source = index;
  try {
    auto stream = ByteStream::Open(s.spec, options_.stream);
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      s.stream = std::move(stream);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) s.stream->Cancel();  // Stop() ran before the stream was known
    }
    const auto k = static_cast<std::size_t>(index);
    const SourceKind kind =
        k < options_.kinds.size() ? options_.kinds[k] : SourceKind::kObservations;
    if (kind != SourceKind::kObservations) {
      RunCsv(index, kind);
      end.arrival = Clock::now();
      Push(std::move(end));
      return;
    }
    // Read only as much as the format needs: a 1 Hz stream delivers slowly.
    ObsFormat format = ObsFormat::kUnknown;
    for (std::size_t need = 96;; need *= 2) {
      const std::string_view head = s.stream->Peek(need);
      format = DetectObsFormatFromHead(head);
      if (format != ObsFormat::kUnknown || head.size() < need || need >= options_.detect_bytes)
        break;
    }
    s.format = format;
    if (s.stream->cancelled()) throw ParseError(s.spec, 0, "stopped before any data");
    auto in = std::make_unique<std::istream>(s.stream.get());
    switch (format) {
      case ObsFormat::kRinex: {
        auto rinex = std::make_unique<RinexObsReader>(std::move(in), s.spec, &s.warnings);
        rinex->SetFilter(options_.rinex_filter);
        s.reader = std::move(rinex);
        break;
      }
      case ObsFormat::kUbx:
        s.reader =
            std::make_unique<UbxReader>(std::move(in), s.spec, &s.warnings, UbxReader::Options());
        break;
      case ObsFormat::kRtcm3: {
        Rtcm3Reader::Options rtcm;
        rtcm.approximate_time = options_.rtcm_approximate_time.value_or(WallClockGpst());
        s.reader = std::make_unique<Rtcm3Reader>(std::move(in), s.spec, &s.warnings, rtcm);
        break;
      }
      case ObsFormat::kUnknown:
        throw ParseError(s.spec, 0,
                         s.stream->bytes_read() == 0
                             ? "stream ended before any data"
                             : "not a supported observation format (RINEX 2/3, UBX, RTCM 3)");
    }
    Item item;
    item.source = index;
    while (s.reader->Next(&item.epoch)) {
      item.arrival = Clock::now();
      s.reader->DrainNavData(&item.nav);
      Push(item);
      item.nav = NavData();
    }
  } catch (const std::exception& e) {
    Item error;
    error.kind = Item::Kind::kError;
    error.source = index;
    error.error = e.what();
    error.arrival = Clock::now();
    Push(std::move(error));
  }
  end.arrival = Clock::now();
  Push(std::move(end));
}

void LiveObsFeed::RunCsv(int index, SourceKind kind) {
  Source& s = *sources_[index];
  s.format = ObsFormat::kUnknown;
  std::istream in(s.stream.get());
  CsvTable table(&in, s.spec, &s.warnings);
  Item item;
  item.source = index;
  const auto push = [&](Item::Kind k) {
    item.kind = k;
    item.arrival = Clock::now();
    Push(item);
  };
  if (kind == SourceKind::kImuCsv) {
    CsvSampleStream<ImuSample> rows(&table, ImuCsv::RowParser(table), &s.warnings);
    while (rows.Next(&item.imu)) push(Item::Kind::kImu);
  } else if (kind == SourceKind::kHeadingCsv) {
    CsvSampleStream<HeadingRecord> rows(&table, HeadingCsv::RowParser(table), &s.warnings);
    while (rows.Next(&item.heading)) push(Item::Kind::kHeading);
  } else {
    CsvSampleStream<WheelSample> rows(&table, WheelCsv::RowParser(table), &s.warnings);
    while (rows.Next(&item.wheel)) push(Item::Kind::kWheel);
  }
}

}  // namespace dualheading::io
