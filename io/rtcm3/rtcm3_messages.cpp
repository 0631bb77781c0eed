// RTCM 3 payload decoders: MSM observations, ephemerides, station position.
#include "dualheading/io/rtcm3/rtcm3_messages.h"

#include <array>
#include <cmath>

#include "dualheading/io/constants.h"
#include "dualheading/io/nav_message/accuracy.h"
#include "dualheading/io/nav_message/bit_fields.h"

namespace dualheading::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

// Resolves a week number known modulo `modulus` against `reference`.
int ResolveWeek(int week_mod, int modulus, int reference_week) {
  int week = reference_week - ((reference_week - week_mod) % modulus + modulus) % modulus;
  if (reference_week - week > modulus / 2) week += modulus;
  return week;
}

}  // namespace

int RtcmMessageNumber(const std::uint8_t* payload, std::size_t size) {
  if (size < 2) return 0;
  return (payload[0] << 4) | (payload[1] >> 4);
}

std::optional<Signal> MsmSignal(GnssSystem system, int id) {
  // Index = signal ID 1..32; "" marks reserved rows.
  static constexpr std::array<const char*, 33> kGps = {
      "",   "",   "1C", "1P", "1W", "",   "",   "", "2C", "2P", "2W",
      "",   "",   "",   "",   "2S", "2L", "2X", "", "",   "",   "",
      "5I", "5Q", "5X", "",   "",   "",   "",   "", "1S", "1L", "1X"};
  static constexpr std::array<const char*, 33> kGlonass = {
      "", "", "1C", "1P", "", "", "", "", "2C", "2P", "", "", "", "", "", "", "",
      "", "", "",   "",   "", "", "", "", "",   "",   "", "", "", "", "", ""};
  static constexpr std::array<const char*, 33> kGalileo = {
      "",   "",   "1C", "1A", "1B", "1X", "1Z", "",   "6C", "6A", "6B",
      "6X", "6Z", "",   "7I", "7Q", "7X", "",   "8I", "8Q", "8X", "",
      "5I", "5Q", "5X", "",   "",   "",   "",   "",   "",   "",   ""};
  static constexpr std::array<const char*, 33> kQzss = {
      "",   "", "1C", "", "", "",   "",   "",   "", "6S", "6L", "6X", "", "",   "",   "2S", "2L",
      "2X", "", "",   "", "", "5I", "5Q", "5X", "", "",   "",   "",   "", "1S", "1L", "1X"};
  static constexpr std::array<const char*, 33> kBeidou = {
      "", "", "2I", "2Q", "2X", "",   "",   "",   "6I", "6Q", "6X", "", "", "",   "7I", "7Q", "7X",
      "", "", "",   "",   "",   "5D", "5P", "5X", "7D", "",   "",   "", "", "1D", "1P", "1X"};
  static constexpr std::array<const char*, 33> kSbas = {
      "", "", "1C", "", "", "", "",   "",   "",   "", "", "", "", "", "", "", "",
      "", "", "",   "", "", "", "5I", "5Q", "5X", "", "", "", "", "", "", ""};
  if (id < 1 || id > 32) return std::nullopt;
  const char* code = "";
  switch (system) {
    case GnssSystem::kGps:
      code = kGps[static_cast<std::size_t>(id)];
      break;
    case GnssSystem::kGlonass:
      code = kGlonass[static_cast<std::size_t>(id)];
      break;
    case GnssSystem::kGalileo:
      code = kGalileo[static_cast<std::size_t>(id)];
      break;
    case GnssSystem::kQzss:
      code = kQzss[static_cast<std::size_t>(id)];
      break;
    case GnssSystem::kBeidou:
      code = kBeidou[static_cast<std::size_t>(id)];
      break;
    case GnssSystem::kSbas:
      code = kSbas[static_cast<std::size_t>(id)];
      break;
    case GnssSystem::kIrnss:
      break;
  }
  if (code[0] == '\0') return std::nullopt;
  return Signal{code[0], code[1]};
}

double MsmLockTimeMin_ms(int i, bool extended) {
  if (!extended) return i == 0 ? 0.0 : std::ldexp(1.0, i + 4);  // DF402
  // DF407: linear up to 63 ms, then segments of 32 steps doubling in size.
  if (i < 64) return i;
  if (i > 704) return 67108864.0;  // reserved values: treat as the maximum
  const int k = (i - 64) / 32 + 1;
  return std::ldexp(1.0, k) * i - k * std::ldexp(1.0, k + 5);
}

double MsmLockTimeUpper_ms(int i, bool extended) {
  if (!extended) return i >= 15 ? INFINITY : (i == 0 ? 32.0 : std::ldexp(1.0, i + 5));
  if (i >= 704) return INFINITY;
  return MsmLockTimeMin_ms(i + 1, true);
}

std::optional<MsmMessage> DecodeMsm(const std::uint8_t* payload, std::size_t size,
                                    std::string* error) {
  BitReader r(payload, size);
  MsmMessage m;
  m.message_number = static_cast<int>(r.U(12));
  const int base = m.message_number / 10 * 10;
  m.msm_type = m.message_number % 10;
  switch (base) {
    case 1070:
      m.system = GnssSystem::kGps;
      break;
    case 1080:
      m.system = GnssSystem::kGlonass;
      break;
    case 1090:
      m.system = GnssSystem::kGalileo;
      break;
    case 1100:
      m.system = GnssSystem::kSbas;
      break;
    case 1110:
      m.system = GnssSystem::kQzss;
      break;
    case 1120:
      m.system = GnssSystem::kBeidou;
      break;
    default:
      Fail(error, "message " + std::to_string(m.message_number) + " is not an MSM");
      return std::nullopt;
  }
  if (m.msm_type < 4 || m.msm_type > 7) {
    Fail(error, "MSM" + std::to_string(m.msm_type) + " is not decoded");
    return std::nullopt;
  }
  m.station_id = static_cast<int>(r.U(12));
  if (m.system == GnssSystem::kGlonass) {
    m.glonass_day_of_week = static_cast<int>(r.U(3));  // DF416
    m.epoch_ms = static_cast<std::uint32_t>(r.U(27));  // DF034
  } else {
    m.epoch_ms = static_cast<std::uint32_t>(r.U(30));  // DF004 / DF248 / DF427 / DF428
  }
  m.multiple_message = r.U(1) != 0;  // DF393
  m.iods = static_cast<int>(r.U(3));
  r.Skip(7 + 2 + 2 + 1 + 3);  // reserved, clock steering, ext. clock, smoothing
  const std::uint64_t sat_mask = r.U(64);
  const std::uint32_t sig_mask = static_cast<std::uint32_t>(r.U(32));
  std::vector<int> sat_ids, sig_ids;
  for (int i = 0; i < 64; ++i)
    if ((sat_mask >> (63 - i)) & 1u) sat_ids.push_back(i + 1);
  for (int i = 0; i < 32; ++i)
    if ((sig_mask >> (31 - i)) & 1u) sig_ids.push_back(i + 1);
  const std::size_t nsat = sat_ids.size(), nsig = sig_ids.size();
  if (nsat * nsig > 64) {
    Fail(error, "MSM cell mask of " + std::to_string(nsat) + "x" + std::to_string(nsig) +
                    " exceeds 64 cells");
    return std::nullopt;
  }
  // Cell mask: per satellite, one bit per signal.
  std::vector<std::pair<std::size_t, int>> cells;  // (satellite index, signal id)
  for (std::size_t s = 0; s < nsat; ++s)
    for (std::size_t g = 0; g < nsig; ++g)
      if (r.U(1)) cells.emplace_back(s, sig_ids[g]);
  const bool extended_sat = m.msm_type == 5 || m.msm_type == 7;
  const bool high_res = m.msm_type == 6 || m.msm_type == 7;
  const bool has_rate = m.msm_type == 5 || m.msm_type == 7;

  std::vector<double> rough_ms(nsat, kNaN), rough_rate(nsat, kNaN);
  std::vector<int> ext(nsat, -1);
  for (std::size_t s = 0; s < nsat; ++s) {
    const auto v = r.U(8);  // DF397
    if (v != 255) rough_ms[s] = static_cast<double>(v);
  }
  if (extended_sat)
    for (std::size_t s = 0; s < nsat; ++s) ext[s] = static_cast<int>(r.U(4));
  for (std::size_t s = 0; s < nsat; ++s)
    rough_ms[s] += static_cast<double>(r.U(10)) * Pow2(-10);  // DF398
  if (has_rate)
    for (std::size_t s = 0; s < nsat; ++s) {
      const auto v = r.S(14);  // DF399 [m/s]
      if (v != -8192) rough_rate[s] = static_cast<double>(v);
    }
  const std::size_t n = cells.size();
  std::vector<double> fine_pr(n, kNaN), fine_ph(n, kNaN), fine_rate(n, kNaN), cnr(n, kNaN);
  std::vector<int> lock(n, 0);
  std::vector<bool> half(n, false);
  for (std::size_t c = 0; c < n; ++c) {
    if (high_res) {
      const auto v = r.S(20);  // DF405, 2^-29 ms
      if (v != -524288) fine_pr[c] = static_cast<double>(v) * Pow2(-29);
    } else {
      const auto v = r.S(15);  // DF400, 2^-24 ms
      if (v != -16384) fine_pr[c] = static_cast<double>(v) * Pow2(-24);
    }
  }
  for (std::size_t c = 0; c < n; ++c) {
    if (high_res) {
      const auto v = r.S(24);  // DF406, 2^-31 ms
      if (v != -8388608) fine_ph[c] = static_cast<double>(v) * Pow2(-31);
    } else {
      const auto v = r.S(22);  // DF401, 2^-29 ms
      if (v != -2097152) fine_ph[c] = static_cast<double>(v) * Pow2(-29);
    }
  }
  for (std::size_t c = 0; c < n; ++c) lock[c] = static_cast<int>(r.U(high_res ? 10 : 4));
  for (std::size_t c = 0; c < n; ++c) half[c] = r.U(1) != 0;  // DF420
  for (std::size_t c = 0; c < n; ++c) {
    const auto v = r.U(high_res ? 10 : 6);  // DF408 (2^-4 dB-Hz) / DF403 (1 dB-Hz)
    if (v != 0) cnr[c] = high_res ? static_cast<double>(v) * 0.0625 : static_cast<double>(v);
  }
  if (has_rate)
    for (std::size_t c = 0; c < n; ++c) {
      const auto v = r.S(15);  // DF404, 0.0001 m/s
      if (v != -16384) fine_rate[c] = static_cast<double>(v) * 1e-4;
    }
  if (r.overrun()) {
    Fail(error, "MSM payload of " + std::to_string(size) + " bytes too short for " +
                    std::to_string(nsat) + " satellites and " + std::to_string(n) + " cells");
    return std::nullopt;
  }
  m.sats.resize(nsat);
  for (std::size_t s = 0; s < nsat; ++s) {
    m.sats[s].sat_id = sat_ids[s];
    m.sats[s].extended_info = ext[s];
  }
  for (std::size_t c = 0; c < n; ++c) {
    const std::size_t s = cells[c].first;
    MsmCell cell;
    cell.signal_id = cells[c].second;
    // NaN rough range (255) propagates: the satellite has no valid range.
    cell.pseudorange_ms = rough_ms[s] + fine_pr[c];
    cell.phaserange_ms = rough_ms[s] + fine_ph[c];
    cell.phaserange_rate_mps = rough_rate[s] + fine_rate[c];
    cell.lock_indicator = lock[c];
    cell.half_cycle = half[c];
    cell.cnr_dbhz = cnr[c];
    m.sats[s].cells.push_back(cell);
  }
  return m;
}

std::optional<int> EphemerisWeek(const std::uint8_t* payload, std::size_t size, bool* full_week) {
  BitReader r(payload, size);
  const int type = static_cast<int>(r.U(12));
  std::optional<int> week;
  *full_week = false;
  if (type == 1019) {
    r.Skip(6);
    week = static_cast<int>(r.U(10));
  } else if (type == 1044) {
    // The week follows the orbit fields (DF452 at bit 12+4+...): skip them.
    r.Skip(4 + 16 + 8 + 16 + 22 + 8 + 16 + 16 + 32 + 16 + 32 + 16 + 32 + 16 + 16 + 32 + 16 + 32 +
           16 + 32 + 24 + 14 + 2);
    week = static_cast<int>(r.U(10));
  } else if (type == 1042) {
    r.Skip(6);
    week = static_cast<int>(r.U(13)) + kBeidouWeekOffset;
    *full_week = true;
  } else if (type == 1045 || type == 1046) {
    r.Skip(6);
    week = static_cast<int>(r.U(12)) + kGalileoWeekOffset;
    *full_week = true;
  }
  if (r.overrun()) return std::nullopt;
  return week;
}

namespace {

constexpr double kRadPerSemicircle = kPi;

// The epochs of a Keplerian ephemeris as broadcast (week number modulo the field width, times
// of week in the constellation's own scale); resolved only after the whole message has been
// read and checked for truncation.
struct BroadcastEpochs {
  TimeScale scale = TimeScale::kGps;
  int week = 0;
  double toc_s = 0, toe_s = 0;
};

// 1019 (GPS) and 1044 (QZSS) share the orbit block but order their clock, week and health
// fields differently around it.
void ReadGpsQzssEphemeris(int type, int ref_week, BitReader* r, KeplerEphemeris* e,
                          BroadcastEpochs* t) {
  if (type == 1019) {
    e->sat = {GnssSystem::kGps, static_cast<int>(r->U(6))};                         // DF009
    t->week = ResolveWeek(static_cast<int>(r->U(10)), 1024, ref_week);              // DF076
    e->accuracy_m = GpsUraMetres(static_cast<int>(r->U(4)));                        // DF077
    r->Skip(2);                                                                     // DF078
    e->idot_radps = static_cast<double>(r->S(14)) * Pow2(-43) * kRadPerSemicircle;  // DF079
    e->iode = static_cast<int>(r->U(8));                                            // DF071
    t->toc_s = static_cast<double>(r->U(16)) * 16.0;                                // DF081
    e->af2_sps2 = static_cast<double>(r->S(8)) * Pow2(-55);                         // DF082
    e->af1_sps = static_cast<double>(r->S(16)) * Pow2(-43);                         // DF083
    e->af0_s = static_cast<double>(r->S(22)) * Pow2(-31);                           // DF084
    e->iodc = static_cast<int>(r->U(10));                                           // DF085
  } else {
    const int id = static_cast<int>(r->U(4));  // DF429: PRN - 192
    e->sat = {GnssSystem::kQzss, id};
    e->type = NavMessageType::kQzssLnav;
    t->toc_s = static_cast<double>(r->U(16)) * 16.0;         // DF430
    e->af2_sps2 = static_cast<double>(r->S(8)) * Pow2(-55);  // DF431
    e->af1_sps = static_cast<double>(r->S(16)) * Pow2(-43);  // DF432
    e->af0_s = static_cast<double>(r->S(22)) * Pow2(-31);    // DF433
    e->iode = static_cast<int>(r->U(8));                     // DF434
  }
  e->crs_m = static_cast<double>(r->S(16)) * Pow2(-5);
  e->delta_n_radps = static_cast<double>(r->S(16)) * Pow2(-43) * kRadPerSemicircle;
  e->m0_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;
  e->cuc_rad = static_cast<double>(r->S(16)) * Pow2(-29);
  e->e = static_cast<double>(r->U(32)) * Pow2(-33);
  e->cus_rad = static_cast<double>(r->S(16)) * Pow2(-29);
  e->sqrt_a_sqrtm = static_cast<double>(r->U(32)) * Pow2(-19);
  t->toe_s = static_cast<double>(r->U(16)) * 16.0;
  e->cic_rad = static_cast<double>(r->S(16)) * Pow2(-29);
  e->omega0_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;
  e->cis_rad = static_cast<double>(r->S(16)) * Pow2(-29);
  e->i0_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;
  e->crc_m = static_cast<double>(r->S(16)) * Pow2(-5);
  e->omega_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;
  e->omega_dot_radps = static_cast<double>(r->S(24)) * Pow2(-43) * kRadPerSemicircle;
  int fit_flag = 0;
  if (type == 1019) {
    e->group_delay_s[0] = static_cast<double>(r->S(8)) * Pow2(-31);  // DF101
    e->health = static_cast<int>(r->U(6));                           // DF102
    r->Skip(1);                                                      // DF103
    fit_flag = static_cast<int>(r->U(1));                            // DF137
  } else {
    e->idot_radps = static_cast<double>(r->S(14)) * Pow2(-43) * kRadPerSemicircle;  // DF450
    r->Skip(2);                                                                     // DF451
    t->week = ResolveWeek(static_cast<int>(r->U(10)), 1024, ref_week);              // DF452
    e->accuracy_m = GpsUraMetres(static_cast<int>(r->U(4)));                        // DF453
    e->health = static_cast<int>(r->U(6));                                          // DF454
    e->group_delay_s[0] = static_cast<double>(r->S(8)) * Pow2(-31);                 // DF455
    e->iodc = static_cast<int>(r->U(10));                                           // DF456
    fit_flag = static_cast<int>(r->U(1));                                           // DF457
  }
  // IS-GPS-200 20.3.4.4: flag 0 = 4 h; flag 1 = longer, 6 h for the
  // usual IODC values. QZSS: 0 = 2 h, 1 = more than 2 h (IS-QZSS).
  if (type == 1019)
    e->fit_interval_h = fit_flag ? 6.0 : 4.0;
  else
    e->fit_interval_h = fit_flag ? 4.0 : 2.0;
}

// 1042: BeiDou D1/D2 ephemeris.
void ReadBeidouEphemeris(BitReader* r, KeplerEphemeris* e, BroadcastEpochs* t) {
  t->scale = TimeScale::kBeidou;
  const int prn = static_cast<int>(r->U(6));  // DF488
  e->sat = {GnssSystem::kBeidou, prn};
  // GEO satellites (C01-C05, C59+) broadcast D2, the others D1.
  e->type = (prn <= 5 || prn >= 59) ? NavMessageType::kBeidouD2 : NavMessageType::kBeidouD1;
  t->week = static_cast<int>(r->U(13));                     // DF489 (BDT week)
  e->accuracy_m = GpsUraMetres(static_cast<int>(r->U(4)));  // DF490
  e->idot_radps = static_cast<double>(r->S(14)) * Pow2(-43) * kRadPerSemicircle;       // DF491
  e->iode = static_cast<int>(r->U(5));                                                 // DF492 AODE
  t->toc_s = static_cast<double>(r->U(17)) * 8.0;                                      // DF493
  e->af2_sps2 = static_cast<double>(r->S(11)) * Pow2(-66);                             // DF494
  e->af1_sps = static_cast<double>(r->S(22)) * Pow2(-50);                              // DF495
  e->af0_s = static_cast<double>(r->S(24)) * Pow2(-33);                                // DF496
  e->iodc = static_cast<int>(r->U(5));                                                 // DF497 AODC
  e->crs_m = static_cast<double>(r->S(18)) * Pow2(-6);                                 // DF498
  e->delta_n_radps = static_cast<double>(r->S(16)) * Pow2(-43) * kRadPerSemicircle;    // DF499
  e->m0_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;           // DF500
  e->cuc_rad = static_cast<double>(r->S(18)) * Pow2(-31);                              // DF501
  e->e = static_cast<double>(r->U(32)) * Pow2(-33);                                    // DF502
  e->cus_rad = static_cast<double>(r->S(18)) * Pow2(-31);                              // DF503
  e->sqrt_a_sqrtm = static_cast<double>(r->U(32)) * Pow2(-19);                         // DF504
  t->toe_s = static_cast<double>(r->U(17)) * 8.0;                                      // DF505
  e->cic_rad = static_cast<double>(r->S(18)) * Pow2(-31);                              // DF506
  e->omega0_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;       // DF507
  e->cis_rad = static_cast<double>(r->S(18)) * Pow2(-31);                              // DF508
  e->i0_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;           // DF509
  e->crc_m = static_cast<double>(r->S(18)) * Pow2(-6);                                 // DF510
  e->omega_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;        // DF511
  e->omega_dot_radps = static_cast<double>(r->S(24)) * Pow2(-43) * kRadPerSemicircle;  // DF512
  e->group_delay_s[0] = static_cast<double>(r->S(10)) * 1e-10;                         // DF513 TGD1
  e->group_delay_s[1] = static_cast<double>(r->S(10)) * 1e-10;                         // DF514 TGD2
  e->health = static_cast<int>(r->U(1));                                               // DF515
  e->fit_interval_h = 0.0;
}

// 1045 (F/NAV) and 1046 (I/NAV): Galileo ephemeris; they differ only after the BGD E1/E5a.
void ReadGalileoEphemeris(int type, BitReader* r, KeplerEphemeris* e, BroadcastEpochs* t) {
  t->scale = TimeScale::kGalileo;
  e->sat = {GnssSystem::kGalileo, static_cast<int>(r->U(6))};  // DF252
  t->week = static_cast<int>(r->U(12));                        // DF289 (GST week)
  e->iode = static_cast<int>(r->U(10));                        // DF290 IODnav
  e->iodc = e->iode;
  e->accuracy_m = GalileoSisaMetres(static_cast<int>(r->U(8)));                        // DF291
  e->idot_radps = static_cast<double>(r->S(14)) * Pow2(-43) * kRadPerSemicircle;       // DF292
  t->toc_s = static_cast<double>(r->U(14)) * 60.0;                                     // DF293
  e->af2_sps2 = static_cast<double>(r->S(6)) * Pow2(-59);                              // DF294
  e->af1_sps = static_cast<double>(r->S(21)) * Pow2(-46);                              // DF295
  e->af0_s = static_cast<double>(r->S(31)) * Pow2(-34);                                // DF296
  e->crs_m = static_cast<double>(r->S(16)) * Pow2(-5);                                 // DF297
  e->delta_n_radps = static_cast<double>(r->S(16)) * Pow2(-43) * kRadPerSemicircle;    // DF298
  e->m0_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;           // DF299
  e->cuc_rad = static_cast<double>(r->S(16)) * Pow2(-29);                              // DF300
  e->e = static_cast<double>(r->U(32)) * Pow2(-33);                                    // DF301
  e->cus_rad = static_cast<double>(r->S(16)) * Pow2(-29);                              // DF302
  e->sqrt_a_sqrtm = static_cast<double>(r->U(32)) * Pow2(-19);                         // DF303
  t->toe_s = static_cast<double>(r->U(14)) * 60.0;                                     // DF304
  e->cic_rad = static_cast<double>(r->S(16)) * Pow2(-29);                              // DF305
  e->omega0_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;       // DF306
  e->cis_rad = static_cast<double>(r->S(16)) * Pow2(-29);                              // DF307
  e->i0_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;           // DF308
  e->crc_m = static_cast<double>(r->S(16)) * Pow2(-5);                                 // DF309
  e->omega_rad = static_cast<double>(r->S(32)) * Pow2(-31) * kRadPerSemicircle;        // DF310
  e->omega_dot_radps = static_cast<double>(r->S(24)) * Pow2(-43) * kRadPerSemicircle;  // DF311
  e->group_delay_s[0] = static_cast<double>(r->S(10)) * Pow2(-32);  // DF312 BGD E1/E5a
  if (type == 1045) {
    e->type = NavMessageType::kGalileoFnav;
    const int e5a_hs = static_cast<int>(r->U(2));   // DF314
    const int e5a_dvs = static_cast<int>(r->U(1));  // DF315
    // RINEX health bits: 3 E5a DVS, 4-5 E5a HS.
    e->health = (e5a_dvs << 3) | (e5a_hs << 4);
    e->data_sources = (1 << 1) | (1 << 8);  // F/NAV, clock for E5a,E1
  } else {
    e->type = NavMessageType::kGalileoInav;
    e->group_delay_s[1] = static_cast<double>(r->S(10)) * Pow2(-32);  // DF313 BGD E1/E5b
    const int e5b_hs = static_cast<int>(r->U(2));                     // DF316
    const int e5b_dvs = static_cast<int>(r->U(1));                    // DF317
    const int e1_hs = static_cast<int>(r->U(2));                      // DF287
    const int e1_dvs = static_cast<int>(r->U(1));                     // DF288
    // RINEX health bits: 0 E1-B DVS, 1-2 E1-B HS, 6 E5b DVS, 7-8 E5b HS.
    e->health = e1_dvs | (e1_hs << 1) | (e5b_dvs << 6) | (e5b_hs << 7);
    e->data_sources = (1 << 0) | (1 << 2) | (1 << 9);  // I/NAV E1-B + E5b, clock E5b,E1
  }
  e->fit_interval_h = 0.0;
}

// Resolves the broadcast week and times of week against the reference time.
void ResolveEphemerisEpochs(const GnssTime& reference, const BroadcastEpochs& t,
                            KeplerEphemeris* e) {
  const int ref_week = reference.Week(TimeScale::kGps);
  int week = t.week;
  if (t.scale == TimeScale::kGalileo) {
    // The 12-bit GST week rolls over every 4096 weeks (2078): resolve anyway.
    week = ResolveWeek(week, 4096, ref_week - kGalileoWeekOffset);
  } else if (t.scale == TimeScale::kBeidou) {
    week = ResolveWeek(week, 8192, ref_week - kBeidouWeekOffset);
  }
  e->toe = GnssTime::FromWeekTow(week, t.toe_s, t.scale);
  // The week field is that of transmission: a toe early in the next week,
  // sent late in this one, belongs to the next week (and vice versa).
  if (e->toe - reference < -0.5 * kSecondsPerWeek) e->toe += kSecondsPerWeek;
  if (e->toe - reference > 0.5 * kSecondsPerWeek) e->toe -= kSecondsPerWeek;
  // toc lies within a few hours of toe, possibly across the week boundary.
  GnssTime toc = GnssTime::FromWeekTow(week, t.toc_s, t.scale);
  if (toc - e->toe > 0.5 * kSecondsPerWeek) toc -= kSecondsPerWeek;
  if (toc - e->toe < -0.5 * kSecondsPerWeek) toc += kSecondsPerWeek;
  e->toc = toc;
}

}  // namespace

std::optional<KeplerEphemeris> DecodeKeplerEphemeris(const std::uint8_t* payload, std::size_t size,
                                                     const GnssTime& reference,
                                                     std::string* error) {
  BitReader r(payload, size);
  const int type = static_cast<int>(r.U(12));
  KeplerEphemeris e;
  e.transmission_time = reference;
  BroadcastEpochs t;
  const int ref_week = reference.Week(TimeScale::kGps);
  if (type == 1019 || type == 1044) {
    ReadGpsQzssEphemeris(type, ref_week, &r, &e, &t);
  } else if (type == 1042) {
    ReadBeidouEphemeris(&r, &e, &t);
  } else if (type == 1045 || type == 1046) {
    ReadGalileoEphemeris(type, &r, &e, &t);
  } else {
    Fail(error, "message " + std::to_string(type) + " is not a Keplerian ephemeris");
    return std::nullopt;
  }
  if (r.overrun()) {
    Fail(error,
         "ephemeris " + std::to_string(type) + " truncated (" + std::to_string(size) + " bytes)");
    return std::nullopt;
  }
  if (e.sat.prn <= 0) {
    Fail(error, "ephemeris " + std::to_string(type) + " with satellite id 0");
    return std::nullopt;
  }
  ResolveEphemerisEpochs(reference, t, &e);
  return e;
}

std::optional<GlonassEphemeris> DecodeGlonassEphemeris(const std::uint8_t* payload,
                                                       std::size_t size, const GnssTime& reference,
                                                       std::string* error) {
  BitReader r(payload, size);
  const int type = static_cast<int>(r.U(12));
  if (type != 1020) {
    Fail(error, "message " + std::to_string(type) + " is not a GLONASS ephemeris");
    return std::nullopt;
  }
  GlonassEphemeris g;
  g.sat = {GnssSystem::kGlonass, static_cast<int>(r.U(6))};  // DF038
  g.frequency_k = static_cast<int>(r.U(5)) - 7;              // DF040
  r.Skip(1 + 1 + 2);                                         // DF104-106
  r.Skip(12);                                                // DF107 tk
  g.health = static_cast<int>(r.U(1));                       // DF108 Bn (MSB)
  r.Skip(1);                                                 // DF109 P2
  const int tb = static_cast<int>(r.U(7));                   // DF110 [15 min]
  for (int axis = 0; axis < 3; ++axis) {
    g.velocity_mps[static_cast<std::size_t>(axis)] =
        static_cast<double>(r.SM(24)) * Pow2(-20) * 1e3;  // km/s
    g.position_m[static_cast<std::size_t>(axis)] = static_cast<double>(r.SM(27)) * Pow2(-11) * 1e3;
    g.acceleration_mps2[static_cast<std::size_t>(axis)] =
        static_cast<double>(r.SM(5)) * Pow2(-30) * 1e3;
  }
  r.Skip(1);                                              // DF120 P3
  g.gamma_n = static_cast<double>(r.SM(11)) * Pow2(-40);  // DF121
  r.Skip(2 + 1);                                          // DF122 P, DF123 ln
  g.tau_n_s = static_cast<double>(r.SM(22)) * Pow2(-30);  // DF124
  r.Skip(5 + 5 + 1 + 4 + 11 + 2 + 1 + 11 + 32 + 5 + 22 + 1 + 7);
  if (r.overrun()) {
    Fail(error, "ephemeris 1020 truncated (" + std::to_string(size) + " bytes)");
    return std::nullopt;
  }
  if (g.sat.prn <= 0 || g.frequency_k < -7 || g.frequency_k > 6) {
    Fail(error, "ephemeris 1020 with satellite " + std::to_string(g.sat.prn) + " / channel " +
                    std::to_string(g.frequency_k) + " out of range");
    return std::nullopt;
  }
  // tb counts 15-minute steps of the UTC(SU) + 3 h day: take the instant
  // with that time of day nearest to the reference.
  const CalendarTime cal = reference.ToCalendar(TimeScale::kGlonass);
  const double tod_ref_s = cal.hour * 3600.0 + cal.minute * 60.0 + cal.second;
  double dt = tb * 900.0 - tod_ref_s;
  if (dt > 0.5 * kSecondsPerDay) dt -= kSecondsPerDay;
  if (dt < -0.5 * kSecondsPerDay) dt += kSecondsPerDay;
  g.toe = reference + dt;
  return g;
}

std::optional<StationPosition> DecodeStationPosition(const std::uint8_t* payload, std::size_t size,
                                                     std::string* error) {
  BitReader r(payload, size);
  const int type = static_cast<int>(r.U(12));
  if (type != 1005 && type != 1006) {
    Fail(error, "message " + std::to_string(type) + " is not a station position");
    return std::nullopt;
  }
  StationPosition p;
  p.station_id = static_cast<int>(r.U(12));                                    // DF003
  r.Skip(6 + 1 + 1 + 1 + 1);                                                   // DF021-DF142
  p.arp_ecef_m.x() = static_cast<double>(r.S(38)) * 1e-4;                      // DF025
  r.Skip(1 + 1);                                                               // DF142, reserved
  p.arp_ecef_m.y() = static_cast<double>(r.S(38)) * 1e-4;                      // DF026
  r.Skip(2);                                                                   // DF364
  p.arp_ecef_m.z() = static_cast<double>(r.S(38)) * 1e-4;                      // DF027
  if (type == 1006) p.antenna_height_m = static_cast<double>(r.U(16)) * 1e-4;  // DF028
  if (r.overrun()) {
    Fail(error, "station position truncated");
    return std::nullopt;
  }
  return p;
}

}  // namespace dualheading::io
