"""Policies on the Gymnasium environment "icub_walk/IcubWalk-v0" (docs/envs.md).

    python py/examples/rl_policies.py [--episodes 3] [--max-steps 5000] [--seed 0] [--robots 4]

Runs a few episodes of each policy and prints, per episode, its length
(control periods of 1 ms), return, distance walked (whole-robot COM, m),
steps (touchdowns) and how it ended:

- "scripted": action="residual" with a zero residual, i.e. the built-in
  walker alone (walk_pd's computed-torque PD on its logged reference);
- "residual noise": the same with a uniform random residual of +-5 % of the
  torque bounds every period;
- "random": action="torque", uniform random torques within the bounds;
- the scripted policy on IcubWalkVectorEnv (``--robots`` robots, reset noise
  from one seed each), its episodes collected through the next-step autoreset.

Needs gymnasium (pip install icub-walk[rl]).
"""

import argparse

import gymnasium as gym
import numpy as np

import icub_walk.envs as E


def episode(env, policy, seed):
    """One episode: (periods, return, info at the end, how it ended)."""
    obs, info = env.reset(seed=seed)
    ret, n = 0.0, 0
    while True:
        obs, r, term, trunc, info = env.step(policy(obs))
        ret += float(r)
        n += 1
        if term or trunc:
            return n, ret, info, info["outcome"] if term else "truncated"


def show(name, rows):
    print(f"{name}:")
    for k, (n, ret, info, end) in enumerate(rows):
        print(
            f"  episode {k}: {n:5d} periods ({n * E.DT_S:.3f} s), return {ret:8.2f}, "
            f"distance {info['distance_m']:+.3f} m, {info['steps']} steps, {end}"
        )
    lengths = [r[0] for r in rows]
    returns = [r[1] for r in rows]
    print(f"  mean length {np.mean(lengths):.1f} periods, mean return {np.mean(returns):.2f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=3)
    ap.add_argument("--max-steps", type=int, default=5000, help="episode length limit, control periods")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--robots", type=int, default=4, help="robots of the vector run")
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)

    env = gym.make(E.ENV_ID, action="residual", max_episode_steps=a.max_steps)
    zero = lambda obs: np.zeros(6)  # noqa: E731
    show("scripted (residual mode, zero residual)",
         [episode(env, zero, a.seed + k) for k in range(a.episodes)])

    noise = lambda obs: rng.uniform(-0.05, 0.05, 6)  # noqa: E731
    show("residual noise (+-5 % of the bounds)",
         [episode(env, noise, a.seed + k) for k in range(a.episodes)])

    env = gym.make(E.ENV_ID, action="torque", max_episode_steps=a.max_steps)
    env.action_space.seed(a.seed)
    rand = lambda obs: env.action_space.sample()  # noqa: E731
    show("random (torque mode)", [episode(env, rand, a.seed + k) for k in range(a.episodes)])

    # The vector env: every robot under the scripted policy, with its own reset noise.
    venv = E.IcubWalkVectorEnv(a.robots, "residual", max_episode_steps=a.max_steps)
    venv.reset(seed=a.seed)
    ret = np.zeros(a.robots)
    done, rows = np.zeros(a.robots, dtype=bool), []
    for _ in range(a.max_steps):
        obs, r, term, trunc, info = venv.step(np.zeros((a.robots, 6)))
        ret += r
        for i in np.flatnonzero(term | trunc):
            d = {k: info[k][i] for k in ("distance_m", "steps", "outcome")}
            rows.append((int(round(info["t_s"][i] / E.DT_S)), ret[i], d, d["outcome"] if term[i] else "truncated"))
            done[i] = True
        if done.all():
            break
    show(f"scripted on IcubWalkVectorEnv ({a.robots} robots)", rows)


if __name__ == "__main__":
    main()
