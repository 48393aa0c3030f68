// One CP-POMDP slot for B grids as fused CPU loops over the grids (cppomdp_rl.envs.fused).
//
// Why by hand: the tensor step of cppomdp_env.py is ~150 small ATen ops per slot, each a pass
// over [B, N*N] uint8 maps with its own dispatch and allocation; at B = 4096 that is ~4 ms per
// slot on a 2-core CPU, and torch.compile's CPU code was slower still (README, #2). Here each
// grid is finished in one pass while its cells are in cache, and at::parallel_for splits the
// grids over torch's own thread pool. The semantics are those of the tensor step, operation for
// operation (same float32 arithmetic, same random numbers): tests/test_env_fused.py checks that
// the two give bit-identical trajectories.
//
// `fused_step` is one slot in two loops, cut where the random numbers are drawn: `move_loop` (the
// move, χ, the visits, the rewards, and which grids drift), then the drift uniforms for the
// drifting grids, drawn from the env's generator in row order exactly as the tensor step's
// torch.rand draws them, then `observe_loop` (drift, true map, channel, belief/AoI, observations,
// counters). `fused_reset` is the partial reset, with its start draws made the same way
// (torch.randint's). Both allocate and return the tensors the slot replaces: outputs may alias
// them, so they are never written again.
#include <torch/extension.h>
#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Parallel.h>
#include <ATen/core/DistributionsHelper.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <vector>

namespace {

constexpr uint8_t UNKNOWN = 0, FREE = 1, OBSTACLE = 2, TARGET = 3;
constexpr int64_t MOVES[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
enum Task : int64_t { DEBRIS = 0, MULING = 1 };
enum Channel : int64_t { CENTRALIZED = 0, DISTRIBUTED = 1, ORACLE = 2 };
constexpr int64_t GRAIN = 64;  // grids per task of the thread pool

// Actions index tables here: one out of range would read out of bounds, so it is an error (as the
// tensor step's IndexError), checked before the loops.
void check_actions(const int64_t* a, int64_t n, int64_t hi, const char* what) {
  for (int64_t i = 0; i < n; ++i)
    TORCH_CHECK(a[i] >= 0 && a[i] < hi, what, " = ", a[i], " is out of range: must be in [0, ", hi, ")");
}

// For each grid where `mask` holds, its rank among those grids (-1 elsewhere): the row of the
// random draws Python made for mask.nonzero(), which lists them in row order.
std::vector<int64_t> rank_of(const bool* mask, int64_t B) {
  std::vector<int64_t> rank(B, -1);
  for (int64_t b = 0, r = 0; b < B; ++b)
    if (mask[b]) rank[b] = r++;
  return rank;
}

// What a reset draws and a drift resamples per grid: the 3 openings z_j (debris) or the (x, y) of
// each of the T targets (muling), as Debris/Muling.reset and .drift draw them.
inline int64_t moving_per_grid(int64_t task, int64_t T) { return task == DEBRIS ? 3 : 2 * T; }

// The raw data of a state tensor, which the loops index as a dense row-major array.
template <typename T>
T* ptr(const at::Tensor& t) {
  TORCH_CHECK(t.is_contiguous() && t.device().is_cpu(), "fused step: a state tensor is not a contiguous CPU tensor");
  return t.data_ptr<T>();
}

struct Geometry {
  int64_t N, task, T;
  int64_t cell(int64_t x, int64_t y) const { return y * N + x; }
};

inline int64_t sq_dist(int64_t ax, int64_t ay, int64_t bx, int64_t by) {
  const int64_t dx = ax - bx, dy = ay - by;
  return dx * dx + dy * dy;
}
inline bool closer(int64_t ax, int64_t ay, int64_t px, int64_t py, int64_t gx, int64_t gy) {
  return sq_dist(ax, ay, gx, gy) < sq_dist(px, py, gx, gy);
}
inline float distance(int64_t ax, int64_t ay, int64_t bx, int64_t by) {
  return std::sqrt(static_cast<float>(sq_dist(ax, ay, bx, by)));
}

// χ(s(k), a(k)) of Debris.progress / Muling.progress for one grid.
struct Progress {
  const Geometry& g;
  const int64_t* wall_of_row;  // [N + 1], -1 outside the walls (row N: off the map)
  const int64_t* openings;     // this grid's [3] (debris)
  const int64_t* targets;      // this grid's [T, 2] (muling)
  const bool* active;          // this grid's [T] (muling)

  bool operator()(int64_t px, int64_t py, int64_t ax, int64_t ay, int64_t action, int64_t vx, int64_t vy,
                  uint8_t entering) const {
    if (g.task == DEBRIS) {
      const bool up_free = action == 2 && entering == FREE;
      const int64_t j = wall_of_row[std::min(py + 1, g.N)];
      bool toward_gap = false;
      if (j >= 0) {
        const int64_t z = openings[j];
        toward_gap = std::llabs(ax - z) < std::llabs(px - z);
      }
      const bool top_row = py == g.N - 1 && closer(ax, ay, px, py, vx, vy);
      return up_free || toward_gap || top_row;
    }
    int64_t n_active = 0;
    for (int64_t t = 0; t < g.T; ++t) n_active += active[t];
    if (n_active == 0) return closer(ax, ay, px, py, vx, vy);
    if (n_active == 1) {
      for (int64_t t = 0; t < g.T; ++t)
        if (active[t] && closer(ax, ay, px, py, targets[2 * t], targets[2 * t + 1])) return true;
      return false;
    }
    // n_active == 2 == T: visiting i first is shorter (as Muling.progress, in float32).
    const float dr0 = distance(px, py, targets[0], targets[1]), dr1 = distance(px, py, targets[2], targets[3]);
    const float dv0 = distance(targets[0], targets[1], vx, vy), dv1 = distance(targets[2], targets[3], vx, vy);
    const bool first0 = dr0 + dv1 < dr1 + dv0, first1 = dr1 + dv0 < dr0 + dv1;
    return (first0 && closer(ax, ay, px, py, targets[0], targets[1])) ||
           (first1 && closer(ax, ay, px, py, targets[2], targets[3]));
  }
};

// Debris: the openings z_j of one grid and its walls (rows of wall j closed except at z_j).
inline void set_walls(int64_t* openings, uint8_t* walls, const int64_t* z, const int64_t* wall_of_row, int64_t N) {
  for (int64_t j = 0; j < 3; ++j) openings[j] = z[j];
  for (int64_t y = 0; y < N; ++y) {
    const int64_t j = wall_of_row[y];
    for (int64_t x = 0; x < N; ++x) walls[y * N + x] = (j >= 0 && x != openings[j]) ? OBSTACLE : FREE;
  }
}

// The true map of one grid from its task state; returns the targets still to visit.
inline int64_t write_true_map(uint8_t* mb, int64_t task, int64_t N, int64_t here, const uint8_t* walls,
                              bool robot_cell_stays_free, const int64_t* targets, const bool* active, int64_t T) {
  const int64_t N2 = N * N;
  int64_t remaining = 0;
  if (task == DEBRIS) {
    std::memcpy(mb, walls, N2);
    if (robot_cell_stays_free) mb[here] = FREE;
  } else {  // FREE, and TARGET under every target still to visit (amax in Muling.true_map)
    std::memset(mb, FREE, N2);
    for (int64_t t = 0; t < T; ++t) {
      if (active[t]) mb[targets[2 * t + 1] * N + targets[2 * t]] = TARGET;
      remaining += active[t];
    }
  }
  return remaining;
}

// Channels 2-4 of one grid's [G, 5, N*N] observation, and channels 0-3 copied to buoys 1..G-1
// (CPPOMDPEnv._observe): robot one-hot, vessel (1 or 1 + targets left), each sensor's view.
inline void finish_observation(uint8_t* ob, const uint8_t* mb, int64_t G, int64_t N, int64_t here, int64_t vessel_cell,
                               uint8_t vessel_value, int64_t channel, int64_t blocks_per_side) {
  const int64_t N2 = N * N, side = N / blocks_per_side;
  std::memset(ob + 2 * N2, 0, 2 * N2);
  ob[2 * N2 + here] = 1;
  ob[3 * N2 + vessel_cell] = vessel_value;
  for (int64_t s = 1; s < G; ++s) std::memcpy(ob + s * 5 * N2, ob, 4 * N2);
  if (channel == DISTRIBUTED) {  // buoy s sees its own block only
    for (int64_t s = 0; s < G; ++s) {
      uint8_t* view = ob + s * 5 * N2 + 4 * N2;
      std::memset(view, UNKNOWN, N2);
      const int64_t x0 = (s % blocks_per_side) * side, y0 = (s / blocks_per_side) * side;
      for (int64_t y = y0; y < y0 + side; ++y) std::memcpy(view + y * N + x0, mb + y * N + x0, side);
    }
  } else {
    std::memcpy(ob + 4 * N2, mb, N2);
  }
}

// The env's torch.Generator, drawn from as torch's CPU kernels draw (serially, under its lock):
// torch.rand's uniform_kernel and torch.randint's random_from_to_kernel, element by element.
struct Draws {
  at::CPUGeneratorImpl* gen;
  std::lock_guard<std::mutex> lock;
  explicit Draws(const at::Generator& g)
      : gen(at::check_generator<at::CPUGeneratorImpl>(g)), lock(gen->mutex_) {}
  at::Tensor rand(int64_t n, int64_t per_row) {  // torch.rand((n, per_row))
    at::Tensor out = at::empty({n, per_row}, at::kFloat);
    float* o = out.data_ptr<float>();
    at::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    for (int64_t i = 0; i < n * per_row; ++i) {
      const float v = static_cast<float>(uniform(gen));
      o[i] = v == 1.0f ? 0.0f : v;
    }
    return out;
  }
  at::Tensor randint(int64_t high, int64_t n, int64_t per_row) {  // torch.randint(high, (n, per_row))
    at::Tensor out = at::empty({n, per_row}, at::kLong);
    int64_t* o = out.data_ptr<int64_t>();
    for (int64_t i = 0; i < n * per_row; ++i) o[i] = at::uniform_int_from_to_distribution<int64_t>(high, 0)(gen);
    return out;
  }
};

int64_t count(const at::Tensor& mask) {
  const bool* m = mask.data_ptr<bool>();
  int64_t n = 0;
  for (int64_t b = 0; b < mask.numel(); ++b) n += m[b];
  return n;
}

}  // namespace

// The move against the map of slot k, χ, the visits, the robot reward, k+1 and the drift mask.
// Writes pos and active in place (no output aliases them); the rest into the given outputs.
void move_loop(const at::Tensor& action, at::Tensor& pos, const at::Tensor& vessel, const at::Tensor& k,
               const at::Tensor& terminated, const at::Tensor& truncated, const at::Tensor& map,
               const at::Tensor& wall_of_row, const at::Tensor& openings, const at::Tensor& targets,
               at::Tensor& active, at::Tensor& reward, at::Tensor& live_out, at::Tensor& comm_out,
               at::Tensor& success_out, at::Tensor& k_out, at::Tensor& drift_out, int64_t N, int64_t K_p,
               int64_t task, int64_t T, bool retreat_penalty, bool chi_executed, bool sigma_progress, double rho_d,
               double sigma_d) {
  const Geometry g{N, task, T};
  const int64_t B = pos.size(0), N2 = N * N;
  const float rho = static_cast<float>(rho_d), sigma = static_cast<float>(sigma_d);
  const int64_t* act = ptr<int64_t>(action);
  int64_t* p = ptr<int64_t>(pos);
  const int64_t* ves = ptr<int64_t>(vessel);
  const int64_t* kk = ptr<int64_t>(k);
  const bool* term = ptr<bool>(terminated);
  const bool* trunc = ptr<bool>(truncated);
  const uint8_t* m = ptr<uint8_t>(map);
  const int64_t* wor = task == DEBRIS ? ptr<int64_t>(wall_of_row) : nullptr;
  const int64_t* op = task == DEBRIS ? ptr<int64_t>(openings) : nullptr;
  const int64_t* tg = task == MULING ? ptr<int64_t>(targets) : nullptr;
  bool* av = task == MULING ? ptr<bool>(active) : nullptr;
  float* rew = ptr<float>(reward);
  bool *live_p = ptr<bool>(live_out), *comm_p = ptr<bool>(comm_out);
  bool *succ_p = ptr<bool>(success_out), *drift_p = ptr<bool>(drift_out);
  int64_t* k_new = ptr<int64_t>(k_out);
  check_actions(act, B, 4, "robot action");

  at::parallel_for(0, B, GRAIN, [&](int64_t lo, int64_t hi) {
    for (int64_t b = lo; b < hi; ++b) {
      const bool live = !(term[b] || trunc[b]);
      const bool comm = live && kk[b] % K_p == 0;
      const int64_t a = act[b], px = p[2 * b], py = p[2 * b + 1], vx = ves[2 * b], vy = ves[2 * b + 1];
      const int64_t ax = px + MOVES[a][0], ay = py + MOVES[a][1];
      const bool inside = ax >= 0 && ax < N && ay >= 0 && ay < N;
      const uint8_t* mb = m + b * N2;
      const uint8_t entering = inside ? mb[g.cell(ax, ay)] : UNKNOWN;
      bool* ab = av ? av + b * T : nullptr;
      const Progress chi{g, wor, op ? op + 3 * b : nullptr, tg ? tg + 2 * T * b : nullptr, ab};
      const bool moved = live && inside && entering != OBSTACLE;
      float chi_net = (moved || !chi_executed) && chi(px, py, ax, ay, a, vx, vy, entering) ? 1.0f : 0.0f;
      if (retreat_penalty && moved && chi(ax, ay, px, py, a ^ 1, vx, vy, mb[g.cell(px, py)])) chi_net -= 1.0f;
      const int64_t nx = moved ? ax : px, ny = moved ? ay : py;
      p[2 * b] = nx;
      p[2 * b + 1] = ny;
      int64_t remaining = 0;
      if (ab) {
        for (int64_t t = 0; t < T; ++t) {
          if (live && tg[2 * T * b + 2 * t] == nx && tg[2 * T * b + 2 * t + 1] == ny) ab[t] = false;
          remaining += ab[t];
        }
      }
      const bool success = live && remaining == 0 && nx == vx && ny == vy;
      float s = sigma;
      if (sigma_progress) {
        const float stage = task == DEBRIS ? static_cast<float>(ny) / static_cast<float>(N - 1)
                                           : static_cast<float>(T - remaining) / static_cast<float>(T);
        s = (1.0f + stage) * sigma;
      }
      rew[b] = success ? rho : (live ? s * chi_net : 0.0f);
      const int64_t kn = kk[b] + (live ? 1 : 0);
      k_new[b] = kn;
      live_p[b] = live;
      comm_p[b] = comm;
      succ_p[b] = success;
      drift_p[b] = live && !success && kn % K_p == 0;
    }
  });
}

// Drift (with the uniforms `u` drawn for the drifting grids, in row order), the true map of slot
// k+1, the channel, the belief/AoI, both groups' observations, sensor rewards and counters.
template <int64_t NC>  // NC > 0: the grid side N known at compile time (see fused_step)
void observe_loop(const at::Tensor& drift, const at::Tensor& u, const at::Tensor& cdf, at::Tensor& pos_t,
                  const at::Tensor& vessel, at::Tensor& openings, at::Tensor& walls, const at::Tensor& wall_of_row,
                  at::Tensor& targets, at::Tensor& active, at::Tensor& map, const at::Tensor& sensor_action,
                  const at::Tensor& live_t, const at::Tensor& comm_t, const at::Tensor& success_t,
                  const at::Tensor& reward_t, const at::Tensor& k_new, const at::Tensor& obs_prev, at::Tensor& obs,
                  const at::Tensor& fov_cells, const at::Tensor& block_cells, at::Tensor& window_collided,
                  at::Tensor& sensor_reward, const at::Tensor& terminated, const at::Tensor& truncated,
                  const at::Tensor& ep_return, const at::Tensor& ep_tx, const at::Tensor& ep_coll,
                  const at::Tensor& ep_deliv, at::Tensor& terminated_out, at::Tensor& truncated_out,
                  at::Tensor& ep_return_out, at::Tensor& ep_tx_out, at::Tensor& ep_coll_out,
                  at::Tensor& ep_deliv_out, at::Tensor& block_out, int64_t N_arg, int64_t K, int64_t task,
                  int64_t T, int64_t channel, int64_t blocks_per_side, int64_t cap, bool targets_left_in_obs,
                  bool robot_cell_stays_free, double eta_d) {
  const int64_t N = NC > 0 ? NC : N_arg;
  const int64_t B = pos_t.size(0), N2 = N * N, G = obs.size(1), F = fov_cells.size(1);
  const int64_t bb = block_cells.size(1);
  const float eta = static_cast<float>(eta_d);
  const bool* dr = ptr<bool>(drift);
  const float* uu = u.numel() ? ptr<float>(u) : nullptr;
  const float* cd = ptr<float>(cdf);
  const int64_t* p = ptr<int64_t>(pos_t);
  const int64_t* ves = ptr<int64_t>(vessel);
  int64_t* op = task == DEBRIS ? ptr<int64_t>(openings) : nullptr;
  uint8_t* wl = task == DEBRIS ? ptr<uint8_t>(walls) : nullptr;
  const int64_t* wor = task == DEBRIS ? ptr<int64_t>(wall_of_row) : nullptr;
  int64_t* tg = task == MULING ? ptr<int64_t>(targets) : nullptr;
  bool* av = task == MULING ? ptr<bool>(active) : nullptr;
  uint8_t* m = ptr<uint8_t>(map);
  const int64_t* sa = ptr<int64_t>(sensor_action);
  const bool *live_p = ptr<bool>(live_t), *comm_p = ptr<bool>(comm_t), *succ_p = ptr<bool>(success_t);
  const float* rew = ptr<float>(reward_t);
  const int64_t* kn = ptr<int64_t>(k_new);
  const uint8_t* prev = ptr<uint8_t>(obs_prev);
  uint8_t* o = ptr<uint8_t>(obs);
  const int64_t* fov = ptr<int64_t>(fov_cells);
  const int64_t* bc = ptr<int64_t>(block_cells);
  bool* wc = ptr<bool>(window_collided);
  float* srew = ptr<float>(sensor_reward);
  const bool *term = ptr<bool>(terminated), *trunc = ptr<bool>(truncated);
  const float* ret = ptr<float>(ep_return);
  const int64_t *tx = ptr<int64_t>(ep_tx), *coll = ptr<int64_t>(ep_coll), *deliv = ptr<int64_t>(ep_deliv);
  bool *term_o = ptr<bool>(terminated_out), *trunc_o = ptr<bool>(truncated_out);
  float* ret_o = ptr<float>(ep_return_out);
  int64_t *tx_o = ptr<int64_t>(ep_tx_out), *coll_o = ptr<int64_t>(ep_coll_out);
  int64_t *deliv_o = ptr<int64_t>(ep_deliv_out), *blk_o = ptr<int64_t>(block_out);

  if (channel == CENTRALIZED) check_actions(sa, B * G, block_cells.size(0), "sensor action");
  const std::vector<int64_t> u_row = rank_of(dr, B);
  const int64_t per_row = moving_per_grid(task, T);
  // DriftSampler: searchsorted(cdf[prev], u, right=True), clamped to N-1.
  auto sample = [&](int64_t prev_z, float x) {
    const float* row = cd + prev_z * N;
    int64_t i = 0;
    while (i < N && row[i] <= x) ++i;
    return std::min(i, N - 1);
  };

  at::parallel_for(0, B, GRAIN, [&](int64_t lo, int64_t hi) {
    std::vector<int64_t> cells(F + bb);
    std::vector<bool> collided(G);
    for (int64_t b = lo; b < hi; ++b) {
      const bool live = live_p[b], comm = comm_p[b], success = succ_p[b];
      const int64_t px = p[2 * b], py = p[2 * b + 1], here = py * N + px;
      uint8_t* mb = m + b * N2;
      // 1. Drift of openings or targets (then the targets that drift onto the robot are visited).
      if (dr[b]) {
        const float* ub = uu + u_row[b] * per_row;
        if (task == DEBRIS) {
          int64_t z[3];
          for (int64_t j = 0; j < 3; ++j) z[j] = sample(op[3 * b + j], ub[j]);
          set_walls(op + 3 * b, wl + b * N2, z, wor, N);
        } else {
          int64_t* tb = tg + 2 * T * b;
          bool* ab = av + T * b;
          for (int64_t t = 0; t < T; ++t) {
            if (ab[t]) {
              tb[2 * t] = sample(tb[2 * t], ub[2 * t]);
              tb[2 * t + 1] = sample(tb[2 * t + 1], ub[2 * t + 1]);
            }
            if (tb[2 * t] == px && tb[2 * t + 1] == py) ab[t] = false;
          }
        }
      }
      // 2. The true map of slot k+1.
      const int64_t remaining = write_true_map(mb, task, N, here, wl ? wl + b * N2 : nullptr, robot_cell_stays_free,
                                               tg ? tg + 2 * T * b : nullptr, av ? av + T * b : nullptr, T);
      // 3. The channel: which block (if any) reaches the robot, who collided.
      int64_t block = -1, n_tx = 0;
      bool any_collision = false;
      const int64_t* ab_s = sa + G * b;
      if (channel == CENTRALIZED) {
        n_tx = comm ? 1 : 0;
        if (comm) block = ab_s[0];
        collided[0] = false;
      } else if (channel == DISTRIBUTED) {
        int64_t first = -1;
        for (int64_t s = 0; s < G; ++s)
          if (comm && ab_s[s] == 1) {
            ++n_tx;
            if (first < 0) first = s;
          }
        if (n_tx == 1) block = first;
        for (int64_t s = 0; s < G; ++s) collided[s] = comm && ab_s[s] == 1 && n_tx >= 2;
        any_collision = n_tx >= 2;
      } else {
        collided[0] = false;
      }
      // 4. Belief and AoI at k+1 (sensor 0's channels 0 and 1), then the sensing.
      uint8_t* ob = o + b * G * 5 * N2;
      const uint8_t* pb = prev + b * G * 5 * N2;
      uint8_t *belief = ob, *aoi = ob + N2;
      if (!live) {  // frozen until reset
        std::memcpy(belief, pb, 2 * N2);
      } else if (channel == ORACLE) {
        std::memcpy(belief, mb, N2);
        std::memset(aoi, 0, N2);
      } else {
        std::memcpy(belief, pb, N2);
        const uint8_t* pa = pb + N2;
        const uint8_t top = static_cast<uint8_t>(cap - 1);
        for (int64_t c = 0; c < N2; ++c) aoi[c] = static_cast<uint8_t>((pa[c] < top ? pa[c] : top) + 1);
        int64_t n = 0;
        const int64_t* fb = fov + here * F;
        for (int64_t i = 0; i < F; ++i) cells[n++] = fb[i];
        if (block >= 0)
          for (int64_t i = 0; i < bb; ++i) cells[n++] = bc[block * bb + i];
        for (int64_t i = 0; i < n; ++i) {
          const int64_t c = cells[i] >= 0 ? cells[i] : here;
          belief[c] = mb[c];
          aoi[c] = 0;
        }
      }
      // 5. One-hots of the robot and the vessel, copies for the other buoys, each sensor's view.
      finish_observation(ob, mb, G, N, here, ves[2 * b + 1] * N + ves[2 * b],
                         static_cast<uint8_t>(targets_left_in_obs ? 1 + remaining : 1), channel, blocks_per_side);
      // 6. Sensor reward shares and episode counters.
      for (int64_t s = 0; s < G; ++s) {
        bool& w = wc[G * b + s];
        if (comm) w = collided[s];
        float r = (w || !live) ? 0.0f : rew[b];
        srew[G * b + s] = r - eta * ((collided[s] && comm) ? 1.0f : 0.0f);
      }
      ret_o[b] = ret[b] + rew[b];
      tx_o[b] = tx[b] + (comm ? n_tx : 0);
      coll_o[b] = coll[b] + ((comm && any_collision) ? 1 : 0);
      deliv_o[b] = deliv[b] + (block >= 0 ? 1 : 0);
      blk_o[b] = block;
      term_o[b] = term[b] || success;
      trunc_o[b] = trunc[b] || (live && !success && kn[b] >= K);
    }
  });
}

// A partial reset (CPPOMDPEnv._reset): the `reset` grids take the start draws (robot column,
// vessel column, openings or target coordinates, one row of each per reset grid in row order),
// zeroed counters, their true map, an unknown belief with the AoI at its cap, the robot's first
// sensing and fresh observations; every other grid keeps its state and observation (copied into
// the new output tensors, as outputs may alias the old ones).
void reset_loop(const at::Tensor& reset, const at::Tensor& start_x, const at::Tensor& vessel_x,
                const at::Tensor& draws, at::Tensor& pos_t, at::Tensor& vessel, at::Tensor& openings,
                at::Tensor& walls, const at::Tensor& wall_of_row, at::Tensor& targets, at::Tensor& active,
                const at::Tensor& k, const at::Tensor& terminated, const at::Tensor& truncated,
                const at::Tensor& ep_return, const at::Tensor& ep_tx, const at::Tensor& ep_coll,
                const at::Tensor& ep_deliv, at::Tensor& k_out, at::Tensor& terminated_out, at::Tensor& truncated_out,
                at::Tensor& ep_return_out, at::Tensor& ep_tx_out, at::Tensor& ep_coll_out, at::Tensor& ep_deliv_out,
                at::Tensor& window_collided, at::Tensor& map, const at::Tensor& obs_prev, at::Tensor& obs,
                const at::Tensor& fov_cells, int64_t N, int64_t task, int64_t T, int64_t channel,
                int64_t blocks_per_side, int64_t cap, bool targets_left_in_obs, bool robot_cell_stays_free) {
  const int64_t B = pos_t.size(0), N2 = N * N, G = obs.size(1), F = fov_cells.size(1), row = G * 5 * N2;
  const bool* rs = ptr<bool>(reset);
  const int64_t *sx = ptr<int64_t>(start_x), *vx = ptr<int64_t>(vessel_x), *dw = ptr<int64_t>(draws);
  int64_t* p = ptr<int64_t>(pos_t);
  int64_t* ves = ptr<int64_t>(vessel);
  int64_t* op = task == DEBRIS ? ptr<int64_t>(openings) : nullptr;
  uint8_t* wl = task == DEBRIS ? ptr<uint8_t>(walls) : nullptr;
  const int64_t* wor = task == DEBRIS ? ptr<int64_t>(wall_of_row) : nullptr;
  int64_t* tg = task == MULING ? ptr<int64_t>(targets) : nullptr;
  bool* av = task == MULING ? ptr<bool>(active) : nullptr;
  const int64_t* kk = ptr<int64_t>(k);
  const bool *term = ptr<bool>(terminated), *trunc = ptr<bool>(truncated);
  const float* ret = ptr<float>(ep_return);
  const int64_t *tx = ptr<int64_t>(ep_tx), *coll = ptr<int64_t>(ep_coll), *deliv = ptr<int64_t>(ep_deliv);
  int64_t* k_o = ptr<int64_t>(k_out);
  bool *term_o = ptr<bool>(terminated_out), *trunc_o = ptr<bool>(truncated_out);
  float* ret_o = ptr<float>(ep_return_out);
  int64_t *tx_o = ptr<int64_t>(ep_tx_out), *coll_o = ptr<int64_t>(ep_coll_out), *deliv_o = ptr<int64_t>(ep_deliv_out);
  bool* wc = ptr<bool>(window_collided);
  uint8_t* m = ptr<uint8_t>(map);
  const uint8_t* prev = ptr<uint8_t>(obs_prev);
  uint8_t* o = ptr<uint8_t>(obs);
  const int64_t* fov = ptr<int64_t>(fov_cells);
  const int64_t per_row = moving_per_grid(task, T);
  const std::vector<int64_t> draw_row = rank_of(rs, B);

  at::parallel_for(0, B, GRAIN, [&](int64_t lo, int64_t hi) {
    for (int64_t b = lo; b < hi; ++b) {
      uint8_t* ob = o + b * row;
      if (!rs[b]) {
        k_o[b] = kk[b], term_o[b] = term[b], trunc_o[b] = trunc[b], ret_o[b] = ret[b];
        tx_o[b] = tx[b], coll_o[b] = coll[b], deliv_o[b] = deliv[b];
        std::memcpy(ob, prev + b * row, row);
        continue;
      }
      const int64_t r = draw_row[b];
      k_o[b] = 0, term_o[b] = false, trunc_o[b] = false, ret_o[b] = 0.0f, tx_o[b] = 0, coll_o[b] = 0, deliv_o[b] = 0;
      for (int64_t s = 0; s < G; ++s) wc[G * b + s] = false;
      const int64_t px = sx[r], py = 0;
      p[2 * b] = px, p[2 * b + 1] = py;
      ves[2 * b] = vx[r], ves[2 * b + 1] = N - 1;
      const int64_t* d = dw + r * per_row;
      if (task == DEBRIS) {
        set_walls(op + 3 * b, wl + b * N2, d, wor, N);
      } else {  // fresh targets; one drawn on the robot's start cell is visited at once
        for (int64_t t = 0; t < T; ++t) {
          tg[2 * T * b + 2 * t] = d[2 * t], tg[2 * T * b + 2 * t + 1] = d[2 * t + 1];
          av[T * b + t] = !(d[2 * t] == px && d[2 * t + 1] == py);
        }
      }
      const int64_t here = py * N + px;
      uint8_t* mb = m + b * N2;
      const int64_t remaining = write_true_map(mb, task, N, here, wl ? wl + b * N2 : nullptr, robot_cell_stays_free,
                                               tg ? tg + 2 * T * b : nullptr, av ? av + T * b : nullptr, T);
      uint8_t *belief = ob, *aoi = ob + N2;
      if (channel == ORACLE) {
        std::memcpy(belief, mb, N2);
        std::memset(aoi, 0, N2);
      } else {
        std::memset(belief, UNKNOWN, N2);
        std::memset(aoi, static_cast<int>(cap), N2);
        for (int64_t i = 0; i < F; ++i) {
          const int64_t c = fov[here * F + i];
          belief[c] = mb[c];
          aoi[c] = 0;
        }
      }
      finish_observation(ob, mb, G, N, here, ves[2 * b + 1] * N + ves[2 * b],
                         static_cast<uint8_t>(targets_left_in_obs ? 1 + remaining : 1), channel, blocks_per_side);
    }
  });
}

// One slot: the move, the drift draws, then the rest. Returns the tensors the slot replaces:
// {robot reward [B, 1], sensor reward [B, G, 1], k, terminated, truncated, ep_return, ep_tx,
//  ep_coll, ep_deliv, obs, live, delivered block} (pos, vessel, map, window_collided and the
// task state are written in place: no output aliases them).
std::vector<at::Tensor> fused_step(
    const at::Tensor& action, const at::Tensor& sensor_action, const at::Generator& generator, const at::Tensor& cdf,
    at::Tensor& pos, const at::Tensor& vessel, const at::Tensor& k, const at::Tensor& terminated,
    const at::Tensor& truncated, const at::Tensor& ep_return, const at::Tensor& ep_tx, const at::Tensor& ep_coll,
    const at::Tensor& ep_deliv, at::Tensor& window_collided, at::Tensor& map, const at::Tensor& obs_prev,
    const at::Tensor& wall_of_row, at::Tensor& openings, at::Tensor& walls, at::Tensor& targets, at::Tensor& active,
    const at::Tensor& fov_cells, const at::Tensor& block_cells, int64_t N, int64_t K, int64_t K_p, int64_t task,
    int64_t T, int64_t channel, int64_t blocks_per_side, int64_t cap, bool targets_left_in_obs,
    bool robot_cell_stays_free, bool retreat_penalty, bool chi_executed, bool sigma_progress, double rho, double sigma,
    double eta) {
  const int64_t B = pos.size(0), G = obs_prev.size(1);
  const auto flags = at::TensorOptions().dtype(at::kBool);
  at::Tensor reward = at::empty({B, 1}, at::kFloat), k_new = at::empty_like(k);
  at::Tensor live = at::empty({B}, flags), comm = at::empty({B}, flags), success = at::empty({B}, flags);
  at::Tensor drift = at::empty({B}, flags);
  move_loop(action, pos, vessel, k, terminated, truncated, map, wall_of_row, openings, targets, active, reward, live,
            comm, success, k_new, drift, N, K_p, task, T, retreat_penalty, chi_executed, sigma_progress, rho, sigma);
  at::Tensor u = Draws(generator).rand(count(drift), moving_per_grid(task, T));  // as Scenario.drift
  at::Tensor sensor_reward = at::empty({B, G, 1}, at::kFloat), obs = at::empty_like(obs_prev);
  at::Tensor term_o = at::empty_like(terminated), trunc_o = at::empty_like(truncated);
  at::Tensor ret_o = at::empty_like(ep_return), tx_o = at::empty_like(ep_tx), coll_o = at::empty_like(ep_coll);
  at::Tensor deliv_o = at::empty_like(ep_deliv), block = at::empty_like(k);
  // The paper's 12 x 12 grid with its side a compile-time constant: the per-grid copies and fills of
  // N*N cells become fixed-size vector moves (~15 % of this loop); any other N runs the same code.
  const auto observe = N == 12 ? observe_loop<12> : observe_loop<0>;
  observe(drift, u, cdf, pos, vessel, openings, walls, wall_of_row, targets, active, map, sensor_action, live,
          comm, success, reward, k_new, obs_prev, obs, fov_cells, block_cells, window_collided, sensor_reward,
          terminated, truncated, ep_return, ep_tx, ep_coll, ep_deliv, term_o, trunc_o, ret_o, tx_o, coll_o, deliv_o,
          block, N, K, task, T, channel, blocks_per_side, cap, targets_left_in_obs, robot_cell_stays_free, eta);
  return {reward, sensor_reward, k_new, term_o, trunc_o, ret_o, tx_o, coll_o, deliv_o, obs, live, block};
}

// The partial reset of the `reset` grids, with the start draws of CPPOMDPEnv._reset_tensors
// (robot column, vessel column, then Scenario.reset's openings or targets, one row per reset
// grid in row order). Returns {k, terminated, truncated, ep_return, ep_tx, ep_coll, ep_deliv, obs}.
std::vector<at::Tensor> fused_reset(
    const at::Tensor& reset, const at::Generator& generator, at::Tensor& pos, at::Tensor& vessel,
    const at::Tensor& k, const at::Tensor& terminated, const at::Tensor& truncated, const at::Tensor& ep_return,
    const at::Tensor& ep_tx, const at::Tensor& ep_coll, const at::Tensor& ep_deliv, at::Tensor& window_collided,
    at::Tensor& map, const at::Tensor& obs_prev, const at::Tensor& wall_of_row, at::Tensor& openings,
    at::Tensor& walls, at::Tensor& targets, at::Tensor& active, const at::Tensor& fov_cells, int64_t N, int64_t task,
    int64_t T, int64_t channel, int64_t blocks_per_side, int64_t cap, bool targets_left_in_obs,
    bool robot_cell_stays_free) {
  const int64_t n = count(reset);
  at::Tensor start_x, vessel_x, draws;
  {
    Draws d(generator);
    start_x = d.randint(N, n, 1);
    vessel_x = d.randint(N, n, 1);
    draws = d.randint(N, n, moving_per_grid(task, T));
  }
  at::Tensor k_o = at::empty_like(k), term_o = at::empty_like(terminated), trunc_o = at::empty_like(truncated);
  at::Tensor ret_o = at::empty_like(ep_return), tx_o = at::empty_like(ep_tx), coll_o = at::empty_like(ep_coll);
  at::Tensor deliv_o = at::empty_like(ep_deliv), obs = at::empty_like(obs_prev);
  reset_loop(reset, start_x, vessel_x, draws, pos, vessel, openings, walls, wall_of_row, targets, active, k,
             terminated, truncated, ep_return, ep_tx, ep_coll, ep_deliv, k_o, term_o, trunc_o, ret_o, tx_o, coll_o,
             deliv_o, window_collided, map, obs_prev, obs, fov_cells, N, task, T, channel, blocks_per_side, cap,
             targets_left_in_obs, robot_cell_stays_free);
  return {k_o, term_o, trunc_o, ret_o, tx_o, coll_o, deliv_o, obs};
}

PYBIND11_MODULE(TORCH_EXTENSION_NAME, mod) {
  mod.def("fused_step", &fused_step, "one CP-POMDP slot: move, χ, drift, map, channel, observations, rewards");
  mod.def("fused_reset", &fused_reset, "partial reset: start state, belief and observations of the reset grids");
}
