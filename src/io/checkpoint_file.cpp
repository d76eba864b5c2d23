#include "sph/io/checkpoint_file.hpp"

#include <boost/crc.hpp>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "sph/data/names.hpp"
#include "sph/io/byte_codec.hpp"
#include "sph/io/config_error.hpp"
#include "sph/io/files.hpp"
#include "sph/io/number_format.hpp"

namespace sph {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view magic = "sph-vis checkpoint\n";

// A fingerprint compares exactly and its differences are read by people: shortest exact forms.
std::string exact_list(std::initializer_list<double> values) {
    std::string text;
    for (const double v : values) {
        if (!text.empty()) text += ' ';
        text += shortest_number(v);
    }
    return text;
}

std::uint32_t crc32(std::string_view bytes) {
    boost::crc_32_type crc;
    crc.process_bytes(bytes.data(), bytes.size());
    return crc.checksum();
}

void write_named(ByteWriter& out, const NamedValues& values) {
    out.u64(values.size());
    for (const auto& [name, value] : values) {
        out.text(name);
        out.text(value);
    }
}

NamedValues read_named(ByteReader& in) {
    NamedValues values;
    for (std::uint64_t n = in.u64(), k = 0; k < n; ++k) {
        std::string name = in.text();
        values.emplace_back(std::move(name), in.text());
    }
    return values;
}

void write_sum(ByteWriter& out, const ExactSum& sum) {
    for (const std::int64_t limb : sum.limbs()) out.i64(limb);
    out.boolean(sum.saw_non_finite());
}

ExactSum read_sum(ByteReader& in) {
    ExactSum::Limbs limbs;
    for (std::int64_t& limb : limbs) limb = in.i64();
    return ExactSum::from_raw(limbs, in.boolean());
}

void write_state(ByteWriter& out, const Snapshot& s) {
    const Particles& p = s.particles;
    for (const auto* field : {&p.x, &p.y, &p.vx, &p.vy, &p.ax, &p.ay, &p.rho_offset}) out.f64s(*field);
    out.i64s(p.id);
    out.f64(s.mass);
    const StepClock& clock = s.stepping.clock;
    out.i64(clock.steps);
    out.i64(clock.outputs);
    out.f64(clock.time);
    out.f64(clock.dt);
    out.boolean(clock.at_output);
    StepRecord record = s.stepping.record;
    record.for_each_field([&out](auto& field) {
        if constexpr (std::is_same_v<std::remove_reference_t<decltype(field)>, double>) {
            out.f64(field);
        } else {
            out.i64(field);
        }
    });
    const LimitExcess& excess = s.stepping.first_excess;
    out.i64(excess.step);
    for (const double v : {excess.time, excess.dt, excess.bound}) out.f64(v);
    out.i64(excess.limit);
    for (const double v : {s.motion.energies.kinetic, s.motion.energies.potential, s.motion.energies.total,
                           s.motion.max_speed}) {
        out.f64(v);
    }
    out.boolean(s.motion.non_finite);
    for (const double v : {s.limits.acoustic, s.limits.viscous, s.limits.force}) out.f64(v);
    write_sum(out, s.tally.density_deviation);
    write_sum(out, s.tally.wall_removed);
    for (const double v : {s.tally.max_density_deviation, s.tally.max_speed, s.tally.max_density}) out.f64(v);
    out.i64(s.tally.excluded);
    out.f64(s.baseline.total);
    out.f64(s.baseline.elastic);
    out.boolean(s.baseline.set);
}

Snapshot read_state(ByteReader& in) {
    Snapshot s;
    Particles& p = s.particles;
    for (auto* field : {&p.x, &p.y, &p.vx, &p.vy, &p.ax, &p.ay, &p.rho_offset}) *field = in.f64s();
    p.id = in.i64s();
    const std::size_t n = p.x.size();
    for (const auto* field : {&p.y, &p.vx, &p.vy, &p.ax, &p.ay, &p.rho_offset}) {
        if (field->size() != n) throw std::runtime_error("its particle fields differ in length");
    }
    if (p.id.size() != n) throw std::runtime_error("its particle fields differ in length");
    for (std::size_t k = 0; k < n; ++k) {
        if (p.id[k] < 0 || (k > 0 && p.id[k] <= p.id[k - 1])) throw std::runtime_error("its particles are not in id order");
    }
    p.rho.assign(n, 0.0);
    p.p.assign(n, 0.0);
    s.mass = in.f64();
    StepClock& clock = s.stepping.clock;
    clock.steps = in.i64();
    clock.outputs = in.i64();
    clock.time = in.f64();
    clock.dt = in.f64();
    clock.at_output = in.boolean();
    s.stepping.record.for_each_field([&in](auto& field) {
        if constexpr (std::is_same_v<std::remove_reference_t<decltype(field)>, double>) {
            field = in.f64();
        } else {
            field = in.i64();
        }
    });
    LimitExcess& excess = s.stepping.first_excess;
    excess.step = in.i64();
    excess.time = in.f64();
    excess.dt = in.f64();
    excess.bound = in.f64();
    excess.limit = static_cast<int>(in.i64());
    s.motion.energies.kinetic = in.f64();
    s.motion.energies.potential = in.f64();
    s.motion.energies.total = in.f64();
    s.motion.max_speed = in.f64();
    s.motion.non_finite = in.boolean();
    s.limits.acoustic = in.f64();
    s.limits.viscous = in.f64();
    s.limits.force = in.f64();
    s.tally.density_deviation = read_sum(in);
    s.tally.wall_removed = read_sum(in);
    s.tally.max_density_deviation = in.f64();
    s.tally.max_speed = in.f64();
    s.tally.max_density = in.f64();
    s.tally.excluded = in.i64();
    s.baseline.total = in.f64();
    s.baseline.elastic = in.f64();
    s.baseline.set = in.boolean();
    s.particle_count = n;
    s.kept = true;
    return s;
}

}  // namespace

NamedValues scene_fingerprint(const Scene& scene) {
    const ModelParams& p = scene.params;
    const Stepping& st = scene.stepping;
    const ParticleSources& sources = scene.particles;
    NamedValues keys = {{"k", shortest_number(p.k)},
                        {"rho0", shortest_number(p.rho0)},
                        {"mu", shortest_number(p.mu)},
                        {"g", shortest_number(p.g)},
                        {"h", shortest_number(p.h)},
                        {"e", shortest_number(p.e)},
                        {"dt", shortest_number(p.dt)},
                        {"box", exact_list({scene.box.x0, scene.box.x1, scene.box.y0, scene.box.y1})},
                        {"walls", std::string(to_string(scene.walls))},
                        {"exclude", scene.exclude ? "true" : "false"},
                        {"dt-mode", std::string(to_string(st.mode))},
                        {"dt-max", shortest_number(st.dt_max)},
                        {"scheme", std::string(to_string(st.scheme))},
                        {"blow-up-speed", shortest_number(st.blow_up_speed)},
                        {"blow-up-density", shortest_number(st.blow_up_density)}};
    // Only when changed: checkpoints written before the key existed read back the default.
    if (st.blow_up_energy != Stepping{}.blow_up_energy) keys.emplace_back("blow-up-energy", shortest_number(st.blow_up_energy));
    if (scene.model == Model::consistent) {
        keys.emplace_back("model", std::string(to_string(scene.model)));
        keys.emplace_back("c0", shortest_number(scene.consistent.c0));
        keys.emplace_back("alpha", shortest_number(scene.consistent.alpha));
        keys.emplace_back("background-pressure", shortest_number(scene.consistent.background_pressure));
        keys.emplace_back("wall-slip", std::string(to_string(scene.consistent.wall_slip)));
        keys.emplace_back("density", std::string(to_string(scene.consistent.density)));
        keys.emplace_back("delta", shortest_number(scene.consistent.delta));
        if (scene.consistent.smoothing_ratio != ConsistentParams{}.smoothing_ratio) {
            keys.emplace_back("smoothing-ratio", shortest_number(scene.consistent.smoothing_ratio));
        }
    }
    std::string terms;
    for (const auto& [term, word] : Names<Term>::words) {
        if (!scene.terms.has(term)) continue;
        if (!terms.empty()) terms += ' ';
        terms += word;
    }
    keys.emplace_back("terms", terms);
    for (const auto& point : sources.points) keys.emplace_back("point", exact_list({point[0], point[1]}));
    for (const auto& b : sources.blocks) keys.emplace_back("block", exact_list({b.x0, b.x1, b.y0, b.y1}));
    for (const auto& d : sources.discs) keys.emplace_back("disc", exact_list({d.cx, d.cy, d.r}));
    keys.emplace_back("spacing", shortest_number(sources.spacing));
    keys.emplace_back("noise", shortest_number(sources.noise));
    keys.emplace_back("seed", std::to_string(sources.seed));
    keys.emplace_back("velocity", exact_list({sources.velocity[0], sources.velocity[1]}));
    return keys;
}

fs::path checkpoint_file(const fs::path& output_dir) {
    return output_dir / "checkpoint" / "state.ckpt";
}

fs::path output_folder_of_checkpoint(const fs::path& path) {
    const fs::path absolute = fs::absolute(path).lexically_normal();
    const fs::path where = absolute.filename().empty() ? absolute.parent_path() : absolute;
    if (fs::is_regular_file(where)) return where.parent_path().parent_path();
    if (where.filename() == "checkpoint" && !fs::is_directory(where / "checkpoint")) return where.parent_path();
    return where;
}

std::string encode_checkpoint(const Checkpoint& checkpoint) {
    ByteWriter payload;
    write_named(payload, checkpoint.scene);
    write_state(payload, checkpoint.state);
    write_named(payload, checkpoint.observers);
    ByteWriter file;
    std::string bytes(magic);
    file.u32(checkpoint_version);
    file.u64(payload.bytes().size());
    bytes += file.bytes();
    bytes += payload.bytes();
    ByteWriter crc;
    crc.u32(crc32(bytes));
    return bytes + crc.bytes();
}

Checkpoint decode_checkpoint(std::string_view bytes) {
    if (bytes.substr(0, magic.size()) != magic) throw std::runtime_error("not an sph-vis checkpoint");
    ByteReader header(bytes.substr(magic.size()));
    try {
        const std::uint32_t version = header.u32();
        if (version != checkpoint_version) {
            throw std::runtime_error("checkpoint version " + std::to_string(version) + "; this sph-vis reads version " +
                                     std::to_string(checkpoint_version));
        }
        const std::uint64_t length = header.u64();
        const std::size_t start = magic.size() + 12;
        if (bytes.size() < start || length != bytes.size() - start - 4) {
            throw std::runtime_error("cut short or padded: " + std::to_string(bytes.size()) + " bytes, expected " +
                                     std::to_string(start + length + 4));
        }
        ByteReader trailer(bytes.substr(start + length));
        if (trailer.u32() != crc32(bytes.substr(0, start + length))) {
            throw std::runtime_error("corrupt (its checksum does not match)");
        }
        ByteReader payload(bytes.substr(start, length));
        Checkpoint checkpoint;
        checkpoint.scene = read_named(payload);
        checkpoint.state = read_state(payload);
        checkpoint.observers = read_named(payload);
        if (!payload.at_end()) throw std::runtime_error("has bytes after its contents");
        return checkpoint;
    } catch (const TruncatedBytes&) {
        throw std::runtime_error("cut short");
    }
}

void write_checkpoint(const fs::path& file, const Checkpoint& checkpoint) {
    fs::create_directories(file.parent_path());
    write_atomically(file, encode_checkpoint(checkpoint));
}

Checkpoint read_checkpoint(const fs::path& path, fs::path* file) {
    fs::path where = path;
    if (fs::is_directory(where)) {
        where = fs::is_regular_file(checkpoint_file(where)) ? checkpoint_file(where) : where / "state.ckpt";
    }
    if (!fs::is_regular_file(where)) {
        throw ConfigError("--restart " + path.string() + ": no checkpoint there (a run writes one when a signal stops it, or with --checkpoint-every)");
    }
    std::ifstream in(where, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw ConfigError(where.string() + ": cannot be read");
    if (file != nullptr) *file = where;
    try {
        return decode_checkpoint(bytes);
    } catch (const std::runtime_error& error) {
        throw ConfigError(where.string() + ": " + error.what());
    }
}

std::string scene_difference(const Checkpoint& checkpoint, const Scene& scene) {
    const NamedValues here = scene_fingerprint(scene);
    const NamedValues& there = checkpoint.scene;
    for (std::size_t k = 0; k < std::max(here.size(), there.size()); ++k) {
        if (k < here.size() && k < there.size() && here[k] == there[k]) continue;
        if (k < here.size() && k < there.size() && here[k].first == there[k].first) {
            return here[k].first + " is " + there[k].second + " there, " + here[k].second + " here";
        }
        // A key that one side has more often (a point more, the consistent model's keys) shifts
        // the rest: name that one.
        const auto count = [](const NamedValues& values, const std::string& key) {
            return std::count_if(values.begin(), values.end(), [&key](const auto& value) { return value.first == key; });
        };
        const bool only_here =
            k >= there.size() || (k < here.size() && count(here, here[k].first) > count(there, here[k].first));
        const auto& differing = only_here ? here[k] : there[k];
        return differing.first + " (" + differing.second + ") is only " + (only_here ? "here" : "there");
    }
    return {};
}

}  // namespace sph
