// OMPL baseline for `lie plan`: RRT-Connect in the Reeds-Shepp space on the
// same scene, the same footprint and the same limits. Not part of the Rust
// workspace and not run by CI; `bench/ompl/run.py` builds and drives it.
//
// Input (standard input, written by run.py from a scene JSON):
//   car LENGTH WIDTH WHEELBASE REAR_OVERHANG
//   start X Y THETA
//   goal X Y THETA
//   bounds XMIN YMIN XMAX YMAX
//   limits PHI_MAX THETA_MAX
//   box CX CY HX HY ANGLE          (any number of obstacle lines)
//   ball CX CY R
//   poly K X1 Y1 ... XK YK          (convex)
// Arguments: SEED TIME_LIMIT RANGE (RANGE <= 0: OMPL's default) SIMPLIFY (0/1)
// Output: one JSON line: solved (an exact solution), time (CPU seconds, of
// planning and simplification), length, cusps, states,
// recheck_ok (the path re-checked at <= 0.5 mm of rear-axle motion),
// rs_distance (the obstacle-free Reeds-Shepp distance, a lower bound).
//
// The turning radius is WHEELBASE / tan(PHI_MAX), so a Reeds-Shepp path is
// a path of the kinematic car with the steering angle jumping between
// -PHI_MAX, 0 and PHI_MAX (what `lie plan` forbids while moving). The
// heading limit |theta| <= THETA_MAX of `lie plan`'s chained coordinates is
// part of the validity check, as are the bounds (the whole footprint).

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <time.h>

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct Pt {
    double x, y;
};

struct Convex {
    std::vector<Pt> v;  // counter-clockwise or clockwise, convex
};

struct Ball {
    Pt c;
    double r;
};

struct Scene {
    double length = 0, width = 0, wheelbase = 0, rear = 0;
    double sx = 0, sy = 0, st = 0, gx = 0, gy = 0, gt = 0;
    double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
    double phi_max = 0, theta_max = 0;
    std::vector<Convex> convex;
    std::vector<Ball> balls;
};

static Convex box(double cx, double cy, double hx, double hy, double a) {
    double c = std::cos(a), s = std::sin(a);
    Convex b;
    const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
        double x = sx[k] * hx, y = sy[k] * hy;
        b.v.push_back({cx + c * x - s * y, cy + s * x + c * y});
    }
    return b;
}

static Convex footprint(const Scene& sc, double x, double y, double t) {
    double c = std::cos(t), s = std::sin(t);
    double ox = x + c * (sc.length / 2 - sc.rear), oy = y + s * (sc.length / 2 - sc.rear);
    return box(ox, oy, sc.length / 2, sc.width / 2, t);
}

// Separating-axis test of two convex polygons.
static bool separated_on_edges(const Convex& a, const Convex& b) {
    size_t n = a.v.size();
    for (size_t i = 0; i < n; ++i) {
        Pt p = a.v[i], q = a.v[(i + 1) % n];
        double nx = q.y - p.y, ny = p.x - q.x;
        double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
        for (auto& w : a.v) {
            double d = nx * w.x + ny * w.y;
            amin = std::min(amin, d), amax = std::max(amax, d);
        }
        for (auto& w : b.v) {
            double d = nx * w.x + ny * w.y;
            bmin = std::min(bmin, d), bmax = std::max(bmax, d);
        }
        if (amax < bmin || bmax < amin) return true;
    }
    return false;
}

static bool intersects(const Convex& a, const Convex& b) {
    return !separated_on_edges(a, b) && !separated_on_edges(b, a);
}

static double seg_dist2(Pt p, Pt a, Pt b) {
    double dx = b.x - a.x, dy = b.y - a.y;
    double t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy);
    t = std::max(0.0, std::min(1.0, t));
    double ex = a.x + t * dx - p.x, ey = a.y + t * dy - p.y;
    return ex * ex + ey * ey;
}

static bool inside(const Convex& a, Pt p) {
    size_t n = a.v.size();
    int sign = 0;
    for (size_t i = 0; i < n; ++i) {
        Pt u = a.v[i], w = a.v[(i + 1) % n];
        double cr = (w.x - u.x) * (p.y - u.y) - (w.y - u.y) * (p.x - u.x);
        int sg = cr > 0 ? 1 : (cr < 0 ? -1 : 0);
        if (sg != 0) {
            if (sign == 0) sign = sg;
            else if (sg != sign) return false;
        }
    }
    return true;
}

static bool intersects(const Convex& a, const Ball& b) {
    if (inside(a, b.c)) return true;
    size_t n = a.v.size();
    for (size_t i = 0; i < n; ++i)
        if (seg_dist2(b.c, a.v[i], a.v[(i + 1) % n]) <= b.r * b.r) return true;
    return false;
}

static bool valid(const Scene& sc, double x, double y, double t) {
    if (std::fabs(std::remainder(t, 2 * M_PI)) > sc.theta_max) return false;
    Convex f = footprint(sc, x, y, t);
    for (auto& p : f.v)
        if (p.x < sc.xmin || p.x > sc.xmax || p.y < sc.ymin || p.y > sc.ymax) return false;
    for (auto& o : sc.convex)
        if (intersects(f, o)) return false;
    for (auto& o : sc.balls)
        if (intersects(f, o)) return false;
    return true;
}

static Scene read_scene(std::istream& in) {
    Scene sc;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string key;
        if (!(ls >> key)) continue;
        if (key == "car") ls >> sc.length >> sc.width >> sc.wheelbase >> sc.rear;
        else if (key == "start") ls >> sc.sx >> sc.sy >> sc.st;
        else if (key == "goal") ls >> sc.gx >> sc.gy >> sc.gt;
        else if (key == "bounds") ls >> sc.xmin >> sc.ymin >> sc.xmax >> sc.ymax;
        else if (key == "limits") ls >> sc.phi_max >> sc.theta_max;
        else if (key == "box") {
            double cx, cy, hx, hy, a;
            ls >> cx >> cy >> hx >> hy >> a;
            sc.convex.push_back(box(cx, cy, hx, hy, a));
        } else if (key == "ball") {
            Ball b;
            ls >> b.c.x >> b.c.y >> b.r;
            sc.balls.push_back(b);
        } else if (key == "poly") {
            int k;
            ls >> k;
            Convex p;
            for (int i = 0; i < k; ++i) {
                Pt q;
                ls >> q.x >> q.y;
                p.v.push_back(q);
            }
            sc.convex.push_back(p);
        } else {
            std::cerr << "unknown line: " << line << "\n";
            std::exit(2);
        }
    }
    return sc;
}

// CPU seconds of this process: the planner is stopped on CPU time, not wall
// time, so that a loaded machine does not starve the baseline.
static double cpu_seconds() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

int main(int argc, char** argv) {
    if (argc != 5) {
        std::cerr << "usage: reeds_shepp_parking SEED TIME_LIMIT RANGE SIMPLIFY < scene.txt\n";
        return 2;
    }
    unsigned long seed = std::stoul(argv[1]);
    double limit = std::stod(argv[2]), range = std::stod(argv[3]);
    bool simplify = std::string(argv[4]) == "1";
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    Scene sc = read_scene(std::cin);

    double rho = sc.wheelbase / std::tan(sc.phi_max);
    auto space = std::make_shared<ob::ReedsSheppStateSpace>(rho);
    ob::RealVectorBounds b(2);
    b.setLow(0, sc.xmin), b.setLow(1, sc.ymin), b.setHigh(0, sc.xmax), b.setHigh(1, sc.ymax);
    space->setBounds(b);
    og::SimpleSetup ss(space);
    auto si = ss.getSpaceInformation();
    ss.setStateValidityChecker([&sc](const ob::State* s) {
        auto* st = s->as<ob::SE2StateSpace::StateType>();
        return valid(sc, st->getX(), st->getY(), st->getYaw());
    });
    // Check motions every 1 cm of Reeds-Shepp length.
    si->setStateValidityCheckingResolution(0.01 / si->getMaximumExtent());
    ob::ScopedState<> start(space), goal(space);
    start[0] = sc.sx, start[1] = sc.sy, start[2] = sc.st;
    goal[0] = sc.gx, goal[1] = sc.gy, goal[2] = sc.gt;
    ss.setStartAndGoalStates(start, goal, 1e-6);
    auto planner = std::make_shared<og::RRTConnect>(si);
    if (range > 0) planner->setRange(range);
    ss.setPlanner(planner);

    double t0 = cpu_seconds();
    ob::PlannerStatus status =
        ss.solve(ob::PlannerTerminationCondition([&] { return cpu_seconds() - t0 > limit; }));
    bool solved = bool(status);
    bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;
    if (solved && exact && simplify) ss.simplifySolution();
    double time = cpu_seconds() - t0;

    double length = 0;
    int cusps = 0;
    size_t states = 0;
    bool recheck = false;
    if (solved && exact) {
        og::PathGeometric& path = ss.getSolutionPath();
        states = path.getStateCount();
        int last = 0;
        recheck = true;
        for (size_t i = 0; i + 1 < states; ++i) {
            const ob::State* a = path.getState(i);
            const ob::State* c = path.getState(i + 1);
            auto rs = space->reedsShepp(a, c);
            for (double l : rs.length_) {
                if (std::fabs(l) < 1e-9) continue;
                int sg = l > 0 ? 1 : -1;
                if (last != 0 && sg != last) ++cusps;
                last = sg;
            }
            double d = rs.length() * rho;
            length += d;
            // Re-check every 0.5 mm of rear-axle motion.
            int steps = int(std::ceil(d / 0.0005));
            ob::State* m = space->allocState();
            for (int k = 0; k <= steps && recheck; ++k) {
                space->interpolate(a, c, double(k) / std::max(steps, 1), m);
                auto* st = m->as<ob::SE2StateSpace::StateType>();
                if (!valid(sc, st->getX(), st->getY(), st->getYaw())) recheck = false;
            }
            space->freeState(m);
        }
    }
    std::cout << "{\"solved\": " << (solved && exact ? "true" : "false") << ", \"time\": " << time
              << ", \"length\": " << length << ", \"cusps\": " << cusps << ", \"states\": " << states
              << ", \"recheck_ok\": " << (recheck ? "true" : "false")
              << ", \"rs_distance\": " << space->distance(start.get(), goal.get()) << "}" << std::endl;
    return 0;
}
