"""PPO on park_env in one file, in the style of CleanRL's ``ppo_continuous_action.py``.

The env comes from ``gym.make_vec``: park_env's batched vector env (N scenes stepped by one
call), in gymnasium's default next-step autoreset mode, under gymnasium's own vector wrappers.

Next-step autoreset: when a scene's episode ends at step t, the observation returned at t is
the episode's last one, and step t + 1 only restarts the scene (its action is ignored, reward
0). So the value after a time limit bootstraps from the real last observation, and the
restart steps are left out of the loss (``valid``).

Seeds: scene i of the vector env draws its episodes from training seed ``seed + i`` of
``park_env.task.suites`` (never an evaluation seed); torch, numpy and Python's ``random`` are seeded
with ``--seed`` too, so a run on the CPU with ``--torch-deterministic`` repeats itself.

Run:  python examples/cleanrl_ppo.py --total-timesteps 200000
Logs: TensorBoard under ``runs/<run name>`` when tensorboard is installed
      (``tensorboard --logdir runs``); always a line per update on stdout.
"""

from __future__ import annotations

import argparse
import random
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from torch import nn
from torch.distributions.normal import Normal

import park_env  # noqa: F401  (registers the env ids and their vector entry points)
from park_env.task.suites import train_seed


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--env-id", default="park_env/ParallelParkingTrack-v0")
    p.add_argument(
        "--max-episode-steps", type=int, default=None, help="episode limit (default: the env's)"
    )
    p.add_argument("--seed", type=int, default=1, help="training seed index (park_env.task.suites)")
    p.add_argument("--torch-deterministic", action=argparse.BooleanOptionalAction, default=True)
    p.add_argument("--torch-threads", type=int, default=1)
    p.add_argument("--total-timesteps", type=int, default=1_000_000)
    p.add_argument("--num-envs", type=int, default=64, help="scenes in the batched vector env")
    p.add_argument("--num-steps", type=int, default=64, help="steps per scene per rollout")
    p.add_argument("--learning-rate", type=float, default=3e-4)
    p.add_argument("--anneal-lr", action=argparse.BooleanOptionalAction, default=True)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--gae-lambda", type=float, default=0.95)
    p.add_argument("--num-minibatches", type=int, default=4)
    p.add_argument("--update-epochs", type=int, default=10)
    p.add_argument("--clip-coef", type=float, default=0.2)
    p.add_argument("--ent-coef", type=float, default=0.0)
    p.add_argument("--vf-coef", type=float, default=0.5)
    p.add_argument("--max-grad-norm", type=float, default=0.5)
    p.add_argument("--run-dir", type=Path, default=Path("runs"), help="TensorBoard logs go here")
    p.add_argument("--save-model", type=Path, default=None, help="write the agent's weights")
    args = p.parse_args(argv)
    for name in ("total_timesteps", "num_envs", "num_steps", "num_minibatches", "update_epochs"):
        if getattr(args, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be >= 1, got {getattr(args, name)}")
    args.batch_size = args.num_envs * args.num_steps
    if args.batch_size < args.num_minibatches:
        p.error(f"num-envs × num-steps ({args.batch_size}) < num-minibatches")
    args.num_iterations = max(1, args.total_timesteps // args.batch_size)
    return args


def make_env(
    env_id: str, num_envs: int, gamma: float, max_episode_steps: int | None
) -> gym.vector.VectorEnv:
    config = {} if max_episode_steps is None else {"max_episode_steps": max_episode_steps}
    # park_env's batched env, in next-step autoreset mode
    envs = gym.make_vec(env_id, num_envs=num_envs, config=config)
    envs = gym.wrappers.vector.RecordEpisodeStatistics(envs)
    envs = gym.wrappers.vector.ClipAction(envs)
    envs = gym.wrappers.vector.NormalizeObservation(envs)
    envs = gym.wrappers.vector.TransformObservation(envs, lambda o: np.clip(o, -10, 10))
    envs = gym.wrappers.vector.NormalizeReward(envs, gamma=gamma)
    envs = gym.wrappers.vector.TransformReward(envs, lambda r: np.clip(r, -10, 10))
    return envs


def layer_init(layer: nn.Linear, std: float = np.sqrt(2), bias_const: float = 0.0) -> nn.Linear:
    nn.init.orthogonal_(layer.weight, std)
    nn.init.constant_(layer.bias, bias_const)
    return layer


class Agent(nn.Module):
    def __init__(self, obs_size: int, action_size: int) -> None:
        super().__init__()
        self.critic = nn.Sequential(
            layer_init(nn.Linear(obs_size, 64)),
            nn.Tanh(),
            layer_init(nn.Linear(64, 64)),
            nn.Tanh(),
            layer_init(nn.Linear(64, 1), std=1.0),
        )
        self.actor_mean = nn.Sequential(
            layer_init(nn.Linear(obs_size, 64)),
            nn.Tanh(),
            layer_init(nn.Linear(64, 64)),
            nn.Tanh(),
            layer_init(nn.Linear(64, action_size), std=0.01),
        )
        self.actor_logstd = nn.Parameter(torch.zeros(1, action_size))

    def get_value(self, x: torch.Tensor) -> torch.Tensor:
        return self.critic(x)

    def get_action_and_value(
        self, x: torch.Tensor, action: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        mean = self.actor_mean(x)
        probs = Normal(mean, self.actor_logstd.expand_as(mean).exp())
        if action is None:
            action = probs.sample()
        return action, probs.log_prob(action).sum(1), probs.entropy().sum(1), self.critic(x)


class Logger:
    """TensorBoard scalars when tensorboard is installed; stdout always."""

    def __init__(self, run_dir: Path, args: argparse.Namespace) -> None:
        self.writer: Any = None
        try:
            from torch.utils.tensorboard import SummaryWriter
        except ImportError:  # tensorboard is optional
            print("tensorboard is not installed: logging to stdout only")
            return
        self.writer = SummaryWriter(str(run_dir))
        table = "\n".join(f"|{k}|{v}|" for k, v in sorted(vars(args).items()))
        self.writer.add_text("hyperparameters", f"|param|value|\n|-|-|\n{table}")

    def scalar(self, tag: str, value: float, step: int) -> None:
        if self.writer is not None:
            self.writer.add_scalar(tag, value, step)

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()


def main(argv: list[str] | None = None) -> dict[str, float]:
    args = parse_args(argv)
    run_name = f"{args.env_id.split('/')[-1]}__cleanrl_ppo__{args.seed}__{int(time.time())}"
    log = Logger(args.run_dir / run_name, args)

    # Seeding: Python, numpy (the minibatch shuffles), torch; the env's scenes below.
    random.seed(args.seed)
    rng = np.random.default_rng(args.seed)
    torch.manual_seed(args.seed)
    torch.backends.cudnn.deterministic = args.torch_deterministic
    torch.use_deterministic_algorithms(args.torch_deterministic)
    torch.set_num_threads(args.torch_threads)
    device = torch.device("cpu")

    envs = make_env(args.env_id, args.num_envs, args.gamma, args.max_episode_steps)
    assert isinstance(envs.single_action_space, gym.spaces.Box), "continuous actions only"
    obs_size = int(np.prod(envs.single_observation_space.shape))
    action_size = int(np.prod(envs.single_action_space.shape))
    agent = Agent(obs_size, action_size).to(device)
    optimizer = torch.optim.Adam(agent.parameters(), lr=args.learning_rate, eps=1e-5)

    shape = (args.num_steps, args.num_envs)
    obs = torch.zeros((*shape, obs_size), device=device)
    actions = torch.zeros((*shape, action_size), device=device)
    logprobs = torch.zeros(shape, device=device)
    rewards = torch.zeros(shape, device=device)
    terminations = torch.zeros(shape, device=device)
    dones = torch.zeros(shape, device=device)  # terminated or truncated
    valid = torch.zeros(shape, dtype=torch.bool, device=device)  # False: a restart step
    values = torch.zeros(shape, device=device)

    global_step = 0
    start_time = time.time()
    next_obs_np, _ = envs.reset(seed=train_seed(args.seed))  # scene i: train seed seed + i
    envs.action_space.seed(args.seed)
    next_obs = torch.as_tensor(next_obs_np, dtype=torch.float32, device=device)
    restarting = torch.zeros(args.num_envs, dtype=torch.bool, device=device)
    stats: dict[str, float] = {}
    returns: list[float] = []
    successes: list[float] = []

    for iteration in range(1, args.num_iterations + 1):
        if args.anneal_lr:
            frac = 1.0 - (iteration - 1.0) / args.num_iterations
            optimizer.param_groups[0]["lr"] = frac * args.learning_rate

        for step in range(args.num_steps):
            global_step += args.num_envs
            obs[step] = next_obs
            valid[step] = ~restarting
            with torch.no_grad():
                action, logprob, _, value = agent.get_action_and_value(next_obs)
            values[step] = value.flatten()
            actions[step] = action
            logprobs[step] = logprob

            next_obs_np, reward, terminated, truncated, infos = envs.step(action.cpu().numpy())
            rewards[step] = torch.as_tensor(reward, dtype=torch.float32, device=device)
            terminations[step] = torch.as_tensor(terminated, dtype=torch.float32, device=device)
            done = np.logical_or(terminated, truncated)
            dones[step] = torch.as_tensor(done, dtype=torch.float32, device=device)
            restarting = torch.as_tensor(done, device=device)  # next step restarts them
            next_obs = torch.as_tensor(next_obs_np, dtype=torch.float32, device=device)

            if "_episode" in infos:  # RecordEpisodeStatistics, at the ended scenes
                ended = infos["_episode"]
                returns += infos["episode"]["r"][ended].tolist()
                successes += infos["success"][ended].astype(float).tolist()
                for r, length in zip(
                    infos["episode"]["r"][ended], infos["episode"]["l"][ended], strict=True
                ):
                    log.scalar("charts/episodic_return", float(r), global_step)
                    log.scalar("charts/episodic_length", float(length), global_step)

        # GAE. values[t + 1] after an ended step is the value of the episode's last
        # observation (next-step autoreset): it bootstraps a time limit, not a termination;
        # (1 - dones[t]) keeps advantages from flowing across an episode boundary.
        with torch.no_grad():
            next_value = agent.get_value(next_obs).reshape(1, -1)
            advantages = torch.zeros_like(rewards)
            lastgaelam = torch.zeros(args.num_envs, device=device)
            for t in reversed(range(args.num_steps)):
                following = next_value[0] if t == args.num_steps - 1 else values[t + 1]
                delta = rewards[t] + args.gamma * following * (1 - terminations[t]) - values[t]
                lastgaelam = delta + args.gamma * args.gae_lambda * (1 - dones[t]) * lastgaelam
                advantages[t] = lastgaelam
            returns_t = advantages + values

        # Flatten the batch and keep the real transitions (not the restart steps).
        keep = valid.reshape(-1)
        b_obs = obs.reshape((-1, obs_size))[keep]
        b_logprobs = logprobs.reshape(-1)[keep]
        b_actions = actions.reshape((-1, action_size))[keep]
        b_advantages = advantages.reshape(-1)[keep]
        b_returns = returns_t.reshape(-1)[keep]
        b_values = values.reshape(-1)[keep]

        n = len(b_obs)
        minibatch_size = max(1, n // args.num_minibatches)
        b_inds = np.arange(n)
        clipfracs = []
        for _ in range(args.update_epochs):
            rng.shuffle(b_inds)
            for start in range(0, n, minibatch_size):
                mb = b_inds[start : start + minibatch_size]
                _, newlogprob, entropy, newvalue = agent.get_action_and_value(
                    b_obs[mb], b_actions[mb]
                )
                logratio = newlogprob - b_logprobs[mb]
                ratio = logratio.exp()
                with torch.no_grad():
                    approx_kl = ((ratio - 1) - logratio).mean()
                    clipfracs.append(((ratio - 1.0).abs() > args.clip_coef).float().mean().item())
                mb_adv = b_advantages[mb]
                if len(mb) > 1:
                    mb_adv = (mb_adv - mb_adv.mean()) / (mb_adv.std() + 1e-8)
                pg_loss = torch.max(
                    -mb_adv * ratio,
                    -mb_adv * torch.clamp(ratio, 1 - args.clip_coef, 1 + args.clip_coef),
                ).mean()
                v_loss = 0.5 * ((newvalue.view(-1) - b_returns[mb]) ** 2).mean()
                entropy_loss = entropy.mean()
                loss = pg_loss - args.ent_coef * entropy_loss + v_loss * args.vf_coef
                optimizer.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(agent.parameters(), args.max_grad_norm)
                optimizer.step()

        y_pred, y_true = b_values.cpu().numpy(), b_returns.cpu().numpy()
        var_y = np.var(y_true)
        explained_var = np.nan if var_y == 0 else 1 - np.var(y_true - y_pred) / var_y
        sps = int(global_step / (time.time() - start_time))
        stats = {
            "global_step": global_step,
            "value_loss": v_loss.item(),
            "policy_loss": pg_loss.item(),
            "entropy": entropy_loss.item(),
            "approx_kl": approx_kl.item(),
            "clipfrac": float(np.mean(clipfracs)),
            "explained_variance": float(explained_var),
            "episodes": len(returns),
            "mean_return_last_100": float(np.mean(returns[-100:])) if returns else np.nan,
            "success_rate_last_100": float(np.mean(successes[-100:])) if successes else np.nan,
        }
        log.scalar("charts/learning_rate", optimizer.param_groups[0]["lr"], global_step)
        for key in ("value_loss", "policy_loss", "entropy", "approx_kl", "clipfrac"):
            log.scalar(f"losses/{key}", stats[key], global_step)
        log.scalar("losses/explained_variance", stats["explained_variance"], global_step)
        log.scalar("charts/success_rate", stats["success_rate_last_100"], global_step)
        log.scalar("charts/SPS", sps, global_step)
        print(
            f"iteration {iteration}/{args.num_iterations} step {global_step} SPS {sps} "
            f"episodes {len(returns)} return(100) {stats['mean_return_last_100']:.2f} "
            f"success(100) {stats['success_rate_last_100']:.2f} "
            f"value_loss {stats['value_loss']:.4f}"
        )

    if args.save_model is not None:
        args.save_model.parent.mkdir(parents=True, exist_ok=True)
        torch.save(agent.state_dict(), args.save_model)
        print(f"model saved to {args.save_model}")
    envs.close()
    log.close()
    return stats


if __name__ == "__main__":
    main()
