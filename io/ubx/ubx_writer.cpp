// UBX encoders. Bit layouts mirror the decoders in io/ubx/ubx_messages.cpp
// (IS-GPS-200, Galileo OS SIS ICD, BeiDou B1I ICD, GLONASS ICD 5.1).
#include "dualheading/io/ubx/ubx_writer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "dualheading/io/constants.h"
#include "dualheading/io/diagnostics.h"
#include "dualheading/io/nav_message/accuracy.h"
#include "dualheading/io/nav_message/bit_fields.h"
#include "dualheading/io/nav_message/crc24q.h"
#include "dualheading/io/ubx/ubx_messages.h"

namespace dualheading::io {
namespace {

void PutU2(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  b[at] = static_cast<std::uint8_t>(v);
  b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void PutU4(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}
void PutR8(std::vector<std::uint8_t>& b, std::size_t at, double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  PutU4(b, at, static_cast<std::uint32_t>(u));
  PutU4(b, at + 4, static_cast<std::uint32_t>(u >> 32));
}
void PutR4(std::vector<std::uint8_t>& b, std::size_t at, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  PutU4(b, at, u);
}

// Value in units of 2^scale_log2 (times pi for semicircle fields given in rad).
std::int64_t Q(double value, int scale_log2) {
  return std::llround(std::ldexp(value, -scale_log2));
}
std::int64_t Qsc(double rad, int scale_log2) { return Q(rad / kPi, scale_log2); }

std::vector<std::uint8_t> SfrbxHeader(int gnss_id, int sv_id, int sig_id, int freq_id,
                                      int num_words) {
  std::vector<std::uint8_t> p(8 + 4 * static_cast<std::size_t>(num_words), 0);
  p[0] = static_cast<std::uint8_t>(gnss_id);
  p[1] = static_cast<std::uint8_t>(sv_id);
  p[2] = static_cast<std::uint8_t>(sig_id);
  p[3] = static_cast<std::uint8_t>(freq_id);
  p[4] = static_cast<std::uint8_t>(num_words);
  p[6] = 2;  // version
  return p;
}

// --- GPS LNAV ---------------------------------------------------------------

// TLM and HOW (TOW count of the next subframe start, subframe id) of the
// subframe starting at `start_tow_s`.
void GpsHeader(std::uint8_t* s, double start_tow_s, int id) {
  SetBits(s, 0, 8, 0x8B);
  SetBits(s, 24, 17,
          static_cast<std::int64_t>(std::fmod(start_tow_s + 6.0, kSecondsPerWeek) / 6.0));
  SetBits(s, 43, 3, id);
}

// Ten words of 24 data bits, parity against D29* = D30* = 0 as u-blox gives it.
std::vector<std::uint8_t> GpsWords(int prn, const std::uint8_t* s) {
  auto p = SfrbxHeader(0, prn, 0, 0, 10);
  for (int w = 0; w < 10; ++w) {
    const std::uint32_t data = GetBits(s, 24 * w, 24);
    PutU4(p, 8 + 4 * static_cast<std::size_t>(w), (data << 6) | GpsLnavParity(data, 0));
  }
  return p;
}

std::vector<std::vector<std::uint8_t>> EncodeGps(const KeplerEphemeris& e, const GnssTime& t) {
  const int week = t.Week();
  const double frame_start = 30.0 * std::floor(t.Tow() / 30.0);
  const int iode = e.iode & 0xFF;
  const int iodc = (e.iodc & 0x300) | iode;  // the decoder needs IODC's low byte = IODE
  std::vector<std::vector<std::uint8_t>> out;
  for (int id = 1; id <= 3; ++id) {
    std::array<std::uint8_t, 30> sf{};
    std::uint8_t* s = sf.data();
    GpsHeader(s, frame_start + 6.0 * (id - 1), id);
    if (id == 1) {
      SetBits(s, 48, 10, week % 1024);
      SetBits(s, 58, 2, 1);  // C/A on L2
      SetBits(s, 60, 4, GpsUraIndex(e.accuracy_m));
      SetBits(s, 64, 6, e.health & 0x3F);
      SetBits(s, 70, 2, iodc >> 8);
      SetBits(s, 160, 8, Q(e.group_delay_s[0], -31));
      SetBits(s, 168, 8, iodc & 0xFF);
      SetBits(s, 176, 16, std::llround(e.toc.Tow() / 16.0));
      SetBits(s, 192, 8, Q(e.af2_sps2, -55));
      SetBits(s, 200, 16, Q(e.af1_sps, -43));
      SetBits(s, 216, 22, Q(e.af0_s, -31));
    } else if (id == 2) {
      SetBits(s, 48, 8, iode);
      SetBits(s, 56, 16, Q(e.crs_m, -5));
      SetBits(s, 72, 16, Qsc(e.delta_n_radps, -43));
      SetBits(s, 88, 32, Qsc(e.m0_rad, -31));
      SetBits(s, 120, 16, Q(e.cuc_rad, -29));
      SetBits(s, 136, 32, Q(e.e, -33));
      SetBits(s, 168, 16, Q(e.cus_rad, -29));
      SetBits(s, 184, 32, Q(e.sqrt_a_sqrtm, -19));
      SetBits(s, 216, 16, std::llround(e.toe.Tow() / 16.0));
      SetBits(s, 232, 1, e.fit_interval_h > 4.0 ? 1 : 0);
    } else {
      SetBits(s, 48, 16, Q(e.cic_rad, -29));
      SetBits(s, 64, 32, Qsc(e.omega0_rad, -31));
      SetBits(s, 96, 16, Q(e.cis_rad, -29));
      SetBits(s, 112, 32, Qsc(e.i0_rad, -31));
      SetBits(s, 144, 16, Q(e.crc_m, -5));
      SetBits(s, 160, 32, Qsc(e.omega_rad, -31));
      SetBits(s, 192, 24, Qsc(e.omega_dot_radps, -43));
      SetBits(s, 216, 8, iode);
      SetBits(s, 224, 14, Qsc(e.idot_radps, -43));
    }
    out.push_back(GpsWords(e.sat.prn, s));
  }
  return out;
}

// --- Galileo I/NAV ----------------------------------------------------------

std::vector<std::uint8_t> GalileoPage(int prn, const std::array<std::uint8_t, 16>& word) {
  std::uint8_t page[32] = {};
  // Even part: even/odd 0, page type 0, word bits 0-111, tail; odd part:
  // even/odd 1, page type 0, word bits 112-127, reserved, CRC-24Q, tail.
  for (int i = 0; i < 112; ++i) SetBits(page, 2 + i, 1, GetBits(word.data(), i, 1));
  SetBits(page, 128, 1, 1);
  for (int i = 0; i < 16; ++i) SetBits(page, 130 + i, 1, GetBits(word.data(), 112 + i, 1));
  std::uint8_t crc_in[25] = {};
  for (int i = 0; i < 114; ++i) SetBits(crc_in, i, 1, GetBits(page, i, 1));
  for (int i = 0; i < 82; ++i) SetBits(crc_in, 114 + i, 1, GetBits(page, 128 + i, 1));
  SetBits(page, 210, 24, Crc24qBits(crc_in, 0, 196));
  auto p = SfrbxHeader(2, prn, 1, 0, 8);  // E1-B
  for (int w = 0; w < 8; ++w)
    PutU4(p, 8 + 4 * static_cast<std::size_t>(w), GetBits(page, 32 * w, 32));
  return p;
}

std::vector<std::vector<std::uint8_t>> EncodeGalileo(const KeplerEphemeris& e, const GnssTime& t) {
  const int wn = t.Week(TimeScale::kGalileo) % 4096;
  const auto tow = static_cast<std::int64_t>(std::floor(t.Tow(TimeScale::kGalileo)));
  const int iod = e.iode & 0x3FF;
  std::array<std::array<std::uint8_t, 16>, 7> w{};
  for (int k = 0; k < 7; ++k) SetBits(w[k].data(), 0, 6, k);
  for (int k = 1; k <= 4; ++k) SetBits(w[k].data(), 6, 10, iod);
  SetBits(w[0].data(), 6, 2, 2);  // time field: WN and TOW follow
  SetBits(w[0].data(), 96, 12, wn);
  SetBits(w[0].data(), 108, 20, tow);
  std::uint8_t* w1 = w[1].data();
  SetBits(w1, 16, 14, std::llround(e.toe.Tow(TimeScale::kGalileo) / 60.0));
  SetBits(w1, 30, 32, Qsc(e.m0_rad, -31));
  SetBits(w1, 62, 32, Q(e.e, -33));
  SetBits(w1, 94, 32, Q(e.sqrt_a_sqrtm, -19));
  std::uint8_t* w2 = w[2].data();
  SetBits(w2, 16, 32, Qsc(e.omega0_rad, -31));
  SetBits(w2, 48, 32, Qsc(e.i0_rad, -31));
  SetBits(w2, 80, 32, Qsc(e.omega_rad, -31));
  SetBits(w2, 112, 14, Qsc(e.idot_radps, -43));
  std::uint8_t* w3 = w[3].data();
  SetBits(w3, 16, 24, Qsc(e.omega_dot_radps, -43));
  SetBits(w3, 40, 16, Qsc(e.delta_n_radps, -43));
  SetBits(w3, 56, 16, Q(e.cuc_rad, -29));
  SetBits(w3, 72, 16, Q(e.cus_rad, -29));
  SetBits(w3, 88, 16, Q(e.crc_m, -5));
  SetBits(w3, 104, 16, Q(e.crs_m, -5));
  SetBits(w3, 120, 8, GalileoSisaIndex(e.accuracy_m));
  std::uint8_t* w4 = w[4].data();
  SetBits(w4, 16, 6, e.sat.prn);
  SetBits(w4, 22, 16, Q(e.cic_rad, -29));
  SetBits(w4, 38, 16, Q(e.cis_rad, -29));
  SetBits(w4, 54, 14, std::llround(e.toc.Tow(TimeScale::kGalileo) / 60.0));
  SetBits(w4, 68, 31, Q(e.af0_s, -34));
  SetBits(w4, 99, 21, Q(e.af1_sps, -46));
  SetBits(w4, 120, 6, Q(e.af2_sps2, -59));
  std::uint8_t* w5 = w[5].data();
  SetBits(w5, 47, 10, Q(e.group_delay_s[0], -32));
  SetBits(w5, 57, 10, Q(e.group_delay_s[1], -32));
  SetBits(w5, 67, 2, (e.health >> 7) & 0x3);  // E5b HS
  SetBits(w5, 69, 2, (e.health >> 1) & 0x3);  // E1-B HS
  SetBits(w5, 71, 1, (e.health >> 6) & 0x1);  // E5b DVS
  SetBits(w5, 72, 1, e.health & 0x1);         // E1-B DVS
  SetBits(w5, 73, 12, wn);
  SetBits(w5, 85, 20, tow);
  // Word type 2 first and 5 last: RTKLIB restarts its set at type 2 and
  // decodes at type 5.
  std::vector<std::vector<std::uint8_t>> out;
  for (const int k : {2, 0, 1, 3, 4, 6, 5}) out.push_back(GalileoPage(e.sat.prn, w[k]));
  return out;
}

// --- BeiDou D1 / D2 ---------------------------------------------------------

std::vector<std::uint8_t> BeidouWords(int prn, int sig_id, const std::array<std::uint8_t, 28>& s) {
  auto p = SfrbxHeader(3, prn, sig_id, 0, 10);
  const std::uint32_t w0 = GetBits(s.data(), 0, 26);
  PutU4(p, 8, (w0 << 4) | BeidouBchParity(w0 & 0x7FF));
  for (int i = 1; i < 10; ++i) {
    const std::uint32_t info = GetBits(s.data(), 26 + 22 * (i - 1), 22);
    const std::uint32_t dword =
        (info << 8) | (BeidouBchParity(info >> 11) << 4) | BeidouBchParity(info & 0x7FF);
    PutU4(p, 8 + 4 * static_cast<std::size_t>(i), dword);
  }
  return p;
}

void BeidouHeader(std::uint8_t* s, int frame_id, std::int64_t sow) {
  SetBits(s, 0, 11, 0x712);
  SetBits(s, 15, 3, frame_id);
  SetBits(s, 18, 20, sow);
}

std::vector<std::vector<std::uint8_t>> EncodeBeidouD1(const KeplerEphemeris& e, const GnssTime& t) {
  const double tow = t.Tow(TimeScale::kBeidou);
  const auto frame_start = static_cast<std::int64_t>(30.0 * std::floor(tow / 30.0));
  std::array<std::array<std::uint8_t, 28>, 3> sf{};
  for (int k = 0; k < 3; ++k) BeidouHeader(sf[k].data(), k + 1, frame_start + 6 * k);
  std::uint8_t* s1 = sf[0].data();
  SetBits(s1, 38, 1, e.health & 0x1);
  SetBits(s1, 39, 5, e.iodc & 0x1F);
  SetBits(s1, 44, 4, GpsUraIndex(e.accuracy_m));
  SetBits(s1, 48, 13, t.Week(TimeScale::kBeidou));
  SetBits(s1, 61, 17, std::llround(e.toc.Tow(TimeScale::kBeidou) / 8.0));
  SetBits(s1, 78, 10, std::llround(e.group_delay_s[0] / 1e-10));
  SetBits(s1, 88, 10, std::llround(e.group_delay_s[1] / 1e-10));
  SetBits(s1, 162, 11, Q(e.af2_sps2, -66));
  SetBits(s1, 173, 24, Q(e.af0_s, -33));
  SetBits(s1, 197, 22, Q(e.af1_sps, -50));
  SetBits(s1, 219, 5, e.iode & 0x1F);
  std::uint8_t* s2 = sf[1].data();
  SetBits(s2, 38, 16, Qsc(e.delta_n_radps, -43));
  SetBits(s2, 54, 18, Q(e.cuc_rad, -31));
  SetBits(s2, 72, 32, Qsc(e.m0_rad, -31));
  SetBits(s2, 104, 32, Q(e.e, -33));
  SetBits(s2, 136, 18, Q(e.cus_rad, -31));
  SetBits(s2, 154, 18, Q(e.crc_m, -6));
  SetBits(s2, 172, 18, Q(e.crs_m, -6));
  SetBits(s2, 190, 32, Q(e.sqrt_a_sqrtm, -19));
  const std::int64_t toe8 = std::llround(e.toe.Tow(TimeScale::kBeidou) / 8.0);
  SetBits(s2, 222, 2, toe8 >> 15);
  std::uint8_t* s3 = sf[2].data();
  SetBits(s3, 38, 15, toe8 & 0x7FFF);
  SetBits(s3, 53, 32, Qsc(e.i0_rad, -31));
  SetBits(s3, 85, 18, Q(e.cic_rad, -31));
  SetBits(s3, 103, 24, Qsc(e.omega_dot_radps, -43));
  SetBits(s3, 127, 18, Q(e.cis_rad, -31));
  SetBits(s3, 145, 14, Qsc(e.idot_radps, -43));
  SetBits(s3, 159, 32, Qsc(e.omega0_rad, -31));
  SetBits(s3, 191, 32, Qsc(e.omega_rad, -31));
  std::vector<std::vector<std::uint8_t>> out;
  for (const auto& s : sf) out.push_back(BeidouWords(e.sat.prn, 0, s));
  return out;
}

// Splits a signed value of msb_bits + lsb_bits into its high (signed) and low parts.
void SetSplit(std::uint8_t* hi_page, int hi_pos, int hi_bits, std::uint8_t* lo_page, int lo_pos,
              int lo_bits, std::int64_t v) {
  SetBits(hi_page, hi_pos, hi_bits, v >> lo_bits);  // arithmetic shift keeps the sign
  SetBits(lo_page, lo_pos, lo_bits, v & ((std::int64_t{1} << lo_bits) - 1));
}

std::vector<std::vector<std::uint8_t>> EncodeBeidouD2(const KeplerEphemeris& e, const GnssTime& t) {
  const double tow = t.Tow(TimeScale::kBeidou);
  const auto sow1 = static_cast<std::int64_t>(30.0 * std::floor(tow / 30.0));
  std::array<std::array<std::uint8_t, 28>, 10> pg{};
  for (int k = 0; k < 10; ++k) {
    BeidouHeader(pg[k].data(), 1, sow1 + 3 * k);
    SetBits(pg[k].data(), 38, 4, k + 1);
  }
  auto P = [&](int k) { return pg[k - 1].data(); };
  SetBits(P(1), 42, 1, e.health & 0x1);
  SetBits(P(1), 43, 5, e.iodc & 0x1F);
  SetBits(P(1), 48, 4, GpsUraIndex(e.accuracy_m));
  SetBits(P(1), 52, 13, t.Week(TimeScale::kBeidou));
  SetBits(P(1), 65, 17, std::llround(e.toc.Tow(TimeScale::kBeidou) / 8.0));
  SetBits(P(1), 82, 10, std::llround(e.group_delay_s[0] / 1e-10));
  SetBits(P(1), 92, 10, std::llround(e.group_delay_s[1] / 1e-10));
  SetBits(P(3), 80, 24, Q(e.af0_s, -33));
  SetSplit(P(3), 104, 4, P(4), 42, 18, Q(e.af1_sps, -50));
  SetBits(P(4), 60, 11, Q(e.af2_sps2, -66));
  SetBits(P(4), 71, 5, e.iode & 0x1F);
  SetBits(P(4), 76, 16, Qsc(e.delta_n_radps, -43));
  SetSplit(P(4), 92, 14, P(5), 42, 4, Q(e.cuc_rad, -31));
  SetBits(P(5), 46, 32, Qsc(e.m0_rad, -31));
  SetBits(P(5), 78, 18, Q(e.cus_rad, -31));
  SetSplit(P(5), 96, 10, P(6), 42, 22, Q(e.e, -33));
  SetBits(P(6), 64, 32, Q(e.sqrt_a_sqrtm, -19));
  SetSplit(P(6), 96, 10, P(7), 42, 8, Q(e.cic_rad, -31));
  SetBits(P(7), 50, 18, Q(e.cis_rad, -31));
  SetBits(P(7), 68, 17, std::llround(e.toe.Tow(TimeScale::kBeidou) / 8.0));
  SetSplit(P(7), 85, 21, P(8), 42, 11, Qsc(e.i0_rad, -31));
  SetBits(P(8), 53, 18, Q(e.crc_m, -6));
  SetBits(P(8), 71, 18, Q(e.crs_m, -6));
  SetSplit(P(8), 89, 19, P(9), 42, 5, Qsc(e.omega_dot_radps, -43));
  SetBits(P(9), 47, 32, Qsc(e.omega0_rad, -31));
  SetSplit(P(9), 79, 27, P(10), 42, 5, Qsc(e.omega_rad, -31));
  SetBits(P(10), 47, 14, Qsc(e.idot_radps, -43));
  std::vector<std::vector<std::uint8_t>> out;
  for (const auto& s : pg) out.push_back(BeidouWords(e.sat.prn, 1, s));
  return out;
}

}  // namespace

std::vector<std::uint8_t> EncodeUbxFrame(std::uint8_t msg_class, std::uint8_t msg_id,
                                         const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> f(6 + payload.size() + 2);
  f[0] = 0xB5;
  f[1] = 0x62;
  f[2] = msg_class;
  f[3] = msg_id;
  PutU2(f, 4, static_cast<std::uint32_t>(payload.size()));
  std::copy(payload.begin(), payload.end(), f.begin() + 6);
  std::uint8_t a = 0, b = 0;  // 8-bit Fletcher over class..payload
  for (std::size_t i = 2; i < 6 + payload.size(); ++i) {
    a = static_cast<std::uint8_t>(a + f[i]);
    b = static_cast<std::uint8_t>(b + a);
  }
  f[6 + payload.size()] = a;
  f[7 + payload.size()] = b;
  return f;
}

std::vector<std::vector<std::uint8_t>> EncodeSfrbx(const KeplerEphemeris& e, const GnssTime& t) {
  switch (e.type) {
    case NavMessageType::kGpsLnav:
      if (e.sat.system == GnssSystem::kGps) return EncodeGps(e, t);
      break;
    case NavMessageType::kGalileoInav:
      return EncodeGalileo(e, t);
    case NavMessageType::kBeidouD1:
    case NavMessageType::kBeidouD2: {
      // The satellite decides the message: GEO broadcast D2, the others D1.
      const bool geo = e.sat.prn <= 5 || e.sat.prn >= 59;
      return geo ? EncodeBeidouD2(e, t) : EncodeBeidouD1(e, t);
    }
    default:
      break;
  }
  return {};
}

std::vector<std::uint8_t> EncodeGpsIonosphereSfrbx(const KlobucharParams& k, int prn,
                                                   const GnssTime& t) {
  std::array<std::uint8_t, 30> sf{};
  std::uint8_t* s = sf.data();
  GpsHeader(s, 30.0 * std::floor(t.Tow() / 30.0) + 18.0, 4);
  SetBits(s, 48, 2, 1);   // data ID
  SetBits(s, 50, 6, 56);  // SV ID 56: page 18
  static constexpr int kAlphaScale[4] = {-30, -27, -24, -24}, kBetaScale[4] = {11, 14, 16, 16};
  for (int i = 0; i < 4; ++i) {
    SetBits(s, 56 + 8 * i, 8, Q(k.alpha[i], kAlphaScale[i]));
    SetBits(s, 88 + 8 * i, 8, Q(k.beta[i], kBetaScale[i]));
  }
  return GpsWords(prn, s);
}

std::vector<std::vector<std::uint8_t>> EncodeSfrbx(const GlonassEphemeris& e, const GnssTime& t) {
  // Strings 1-4 at the start of the 30 s frame containing t (Moscow time).
  const CalendarTime now = t.ToCalendar(TimeScale::kGlonass);
  const double tod_s = now.hour * 3600.0 + now.minute * 60.0 + std::floor(now.second);
  const auto frame_s = static_cast<int>(30.0 * std::floor(tod_s / 30.0));
  const CalendarTime toe_cal = e.toe.ToCalendar(TimeScale::kGlonass);
  const double toe_tod_s = toe_cal.hour * 3600.0 + toe_cal.minute * 60.0 + toe_cal.second;
  const auto tb = static_cast<int>(std::lround(toe_tod_s / 900.0)) % 96;
  std::vector<std::vector<std::uint8_t>> out;
  for (int m = 1; m <= 4; ++m) {
    std::uint8_t s[16] = {};
    SetBits(s, 1, 4, m);
    if (m <= 3) {
      const int k = m - 1;
      SetSignMagnitudeBits(s, 21, 24, Q(e.velocity_mps[k] * 1e-3, -20));
      SetSignMagnitudeBits(s, 45, 5, Q(e.acceleration_mps2[k] * 1e-3, -30));
      SetSignMagnitudeBits(s, 50, 27, Q(e.position_m[k] * 1e-3, -11));
    }
    if (m == 1) {
      SetBits(s, 9, 5, frame_s / 3600);
      SetBits(s, 14, 6, (frame_s / 60) % 60);
      SetBits(s, 20, 1, (frame_s % 60) / 30);
    } else if (m == 2) {
      SetBits(s, 5, 1, e.health != 0 ? 1 : 0);  // MSB of Bn
      SetBits(s, 9, 7, tb);
    } else if (m == 3) {
      SetSignMagnitudeBits(s, 6, 11, Q(e.gamma_n, -40));
    } else {
      SetSignMagnitudeBits(s, 5, 22, Q(e.tau_n_s, -30));
      SetBits(s, 70, 5, e.sat.prn);
      SetBits(s, 75, 2, 1);  // GLONASS-M
    }
    SetBits(s, 77, 8, GlonassHamming(s));
    auto p = SfrbxHeader(6, e.sat.prn, 0, e.frequency_k + 7, 4);
    for (int w = 0; w < 4; ++w)
      PutU4(p, 8 + 4 * static_cast<std::size_t>(w), GetBits(s, 32 * w, 32));
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<std::uint8_t> RawxEncoder::Encode(const ObsEpoch& epoch) {
  struct Meas {
    UbxSignalId id;
    int freq_id;
    const SignalObs* obs;
    SatId sat;
  };
  std::vector<Meas> ms;
  for (const auto& s : epoch.sats)
    for (const auto& o : s.signals) {
      const auto id = ToUbxSignal(s.sat, o.signal);
      if (!id) {
        ++summary_.unmapped_signals;
        continue;
      }
      ms.push_back({*id, s.sat.system == GnssSystem::kGlonass ? s.glonass_k + 7 : 0, &o, s.sat});
    }
  if (ms.size() > 255) {
    ms.resize(255);
    ++summary_.truncated_epochs;
  }
  std::vector<std::uint8_t> p(16 + 32 * ms.size(), 0);
  PutR8(p, 0, epoch.time.Tow());
  PutU2(p, 8, static_cast<std::uint32_t>(epoch.time.Week()));
  p[10] = static_cast<std::uint8_t>(GpsUtcLeapSeconds(epoch.time));
  p[11] = static_cast<std::uint8_t>(ms.size());
  p[12] = 0x1;  // leap seconds valid
  p[13] = 1;    // version
  std::map<std::pair<SatId, Signal>, GnssTime> started;
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const SignalObs& o = *ms[i].obs;
    const std::size_t at = 16 + 32 * i;
    std::uint8_t trk = 0;
    if (o.HasPseudorange()) {
      PutR8(p, at, o.pseudorange_m);
      trk |= 0x1;
    }
    std::uint32_t lock_ms = 0;
    if (o.HasPhase()) {
      PutR8(p, at + 8, o.phase_cycles);
      trk |= 0x2;
      if (!(o.phase_lli & kLliHalfCycle)) trk |= 0x4;
      const auto key = std::make_pair(ms[i].sat, o.signal);
      const auto it = lock_start_.find(key);
      const GnssTime start =
          (it == lock_start_.end() || (o.phase_lli & kLliSlip)) ? epoch.time : it->second;
      started[key] = start;
      lock_ms = static_cast<std::uint32_t>(
          std::min(std::llround(1e3 * (epoch.time - start)), static_cast<long long>(64500)));
    }
    if (o.HasDoppler()) PutR4(p, at + 16, static_cast<float>(o.doppler_hz));
    p[at + 20] = static_cast<std::uint8_t>(ms[i].id.gnss_id);
    p[at + 21] = static_cast<std::uint8_t>(ms[i].id.sv_id);
    p[at + 22] = static_cast<std::uint8_t>(ms[i].id.sig_id);
    p[at + 23] = static_cast<std::uint8_t>(ms[i].freq_id);
    PutU2(p, at + 24, lock_ms);
    const double snr = o.snr_dbhz == o.snr_dbhz ? o.snr_dbhz : 0.0;
    p[at + 26] = static_cast<std::uint8_t>(std::clamp(std::lround(snr), 0L, 255L));
    p[at + 27] = 5;  // prStdev 0.32 m
    p[at + 28] = 1;  // cpStdev 0.004 cycles
    p[at + 29] = 5;  // doStdev
    p[at + 30] = trk;
    ++summary_.measurements;
  }
  lock_start_ = std::move(started);
  return p;
}

UbxWriter::UbxWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw ParseError(path, 0, "cannot create the UBX file");
}

UbxWriter::~UbxWriter() {
  if (file_) std::fclose(file_);
}

void UbxWriter::WriteFrame(std::uint8_t msg_class, std::uint8_t msg_id,
                           const std::vector<std::uint8_t>& payload) {
  if (!file_) throw ParseError(path_, 0, "UBX file already closed");
  const auto f = EncodeUbxFrame(msg_class, msg_id, payload);
  if (std::fwrite(f.data(), 1, f.size(), file_) != f.size())
    throw ParseError(path_, 0, "write failed");
  ++frames_;
}

void UbxWriter::WriteEpoch(const ObsEpoch& epoch) {
  WriteFrame(kUbxClassRxm, kUbxIdRxmRawx, rawx_.Encode(epoch));
}

bool UbxWriter::WriteEphemeris(const KeplerEphemeris& e, const GnssTime& t) {
  const auto pages = EncodeSfrbx(e, t);
  for (const auto& p : pages) WriteFrame(kUbxClassRxm, kUbxIdRxmSfrbx, p);
  return !pages.empty();
}

bool UbxWriter::WriteEphemeris(const GlonassEphemeris& e, const GnssTime& t) {
  for (const auto& p : EncodeSfrbx(e, t)) WriteFrame(kUbxClassRxm, kUbxIdRxmSfrbx, p);
  return true;
}

void UbxWriter::WriteIonosphere(const KlobucharParams& k, int gps_prn, const GnssTime& t) {
  WriteFrame(kUbxClassRxm, kUbxIdRxmSfrbx, EncodeGpsIonosphereSfrbx(k, gps_prn, t));
}

void UbxWriter::Close() {
  if (!file_) return;
  const bool ok = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) throw ParseError(path_, 0, "write failed");
}

}  // namespace dualheading::io
