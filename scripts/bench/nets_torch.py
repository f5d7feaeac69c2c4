#!/usr/bin/env python3
# The PyTorch reference for scripts/bench/nets.sh: the same DDPG and PPO updates as
# tests/nets/nets_bench.cc (same shapes, same losses, Adam), written the usual CleanRL way, on one
# CPU thread. Prints key=value lines. The DDPG update is timed twice: as CleanRL writes it (the
# actor loss also back-propagates into the critic's weights) and with the critic frozen during
# the actor step (the same work as nets_bench).
import argparse
import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
import torch  # noqa: E402
import torch.nn as nn  # noqa: E402

torch.set_num_threads(1)
torch.manual_seed(0)

OBS, ACT = 11, 3


def mlp(sizes, act, out_act=None):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1]))
        if i < len(sizes) - 2:
            layers.append(act())
    if out_act is not None:
        layers.append(out_act())
    return nn.Sequential(*layers)


class Actor(nn.Module):
    def __init__(self, hidden):
        super().__init__()
        self.net = mlp([OBS, hidden, hidden, ACT], nn.ReLU, nn.Tanh)
        self.register_buffer("scale", torch.ones(ACT))
        self.register_buffer("bias", torch.zeros(ACT))

    def forward(self, s):
        return self.net(s) * self.scale + self.bias


class Critic(nn.Module):
    def __init__(self, hidden):
        super().__init__()
        self.net = mlp([OBS + ACT, hidden, hidden, 1], nn.ReLU)

    def forward(self, s, a):
        return self.net(torch.cat([s, a], 1))


def make_ddpg(batch, hidden, freeze_critic=False):
    actor, critic = Actor(hidden), Critic(hidden)
    actor_t, critic_t = Actor(hidden), Critic(hidden)
    actor_t.load_state_dict(actor.state_dict())
    critic_t.load_state_dict(critic.state_dict())
    a_opt = torch.optim.Adam(actor.parameters(), lr=1e-4)
    c_opt = torch.optim.Adam(critic.parameters(), lr=1e-3)
    s = torch.randn(batch, OBS)
    a = torch.rand(batch, ACT) * 2 - 1
    r = torch.randn(batch, 1)
    s2 = torch.randn(batch, OBS)
    nd = torch.ones(batch, 1)
    gamma, tau = 0.99, 0.005
    pairs = list(zip(actor.parameters(), actor_t.parameters())) + list(
        zip(critic.parameters(), critic_t.parameters()))

    def update():
        with torch.no_grad():
            y = r + gamma * nd * critic_t(s2, actor_t(s2))
        c_loss = ((critic(s, a) - y) ** 2).mean()
        c_opt.zero_grad()
        c_loss.backward()
        c_opt.step()
        if freeze_critic:  # skip the critic's weight gradients, as nets_bench does
            critic.requires_grad_(False)
        a_loss = -critic(s, actor(s)).mean()
        a_opt.zero_grad()
        a_loss.backward()
        a_opt.step()
        if freeze_critic:
            critic.requires_grad_(True)
        with torch.no_grad():
            for p, pt in pairs:
                pt.mul_(1 - tau).add_(p, alpha=tau)

    return update


def make_ppo(batch, hidden):
    pi = mlp([OBS, hidden, hidden, ACT], nn.Tanh)
    log_std = nn.Parameter(torch.zeros(ACT))
    v = mlp([OBS, hidden, hidden, 1], nn.Tanh)
    params = list(pi.parameters()) + [log_std] + list(v.parameters())
    opt = torch.optim.Adam(params, lr=3e-4, eps=1e-5)
    s = torch.randn(batch, OBS)
    a = torch.randn(batch, ACT)
    old_logp = torch.randn(batch) - 3
    adv = torch.randn(batch)
    ret = torch.randn(batch)
    clip, ent_coef, vf_coef = 0.2, 0.0, 0.5

    def update():
        mean = pi(s)
        std = log_std.exp().expand_as(mean)
        dist = torch.distributions.Normal(mean, std)
        logp = dist.log_prob(a).sum(1)
        ent = dist.entropy().sum(1)
        ratio = (logp - old_logp).exp()
        pg = torch.max(-adv * ratio, -adv * ratio.clamp(1 - clip, 1 + clip)).mean()
        v_loss = 0.5 * ((v(s).squeeze(1) - ret) ** 2).mean()
        loss = pg - ent_coef * ent.mean() + vf_coef * v_loss
        opt.zero_grad()
        loss.backward()
        nn.utils.clip_grad_norm_(params, 0.5)
        opt.step()

    return update


def rate(update, seconds, repeats):
    for _ in range(3):
        update()
    n = 1
    while True:  # calibrate one repeat to ~seconds
        t = time.perf_counter()
        for _ in range(n):
            update()
        dt = time.perf_counter() - t
        if dt > seconds / 4:
            break
        n *= 2
    n = max(1, int(n * seconds / dt))
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(n):
            update()
        rates.append(n / (time.perf_counter() - t))
    return statistics.median(rates)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--seconds", type=float, default=1.0)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    ddpg = rate(make_ddpg(256, 256), args.seconds, args.repeats)
    ddpg_frozen = rate(make_ddpg(256, 256, freeze_critic=True), args.seconds, args.repeats)
    ppo = rate(make_ppo(64, 64), args.seconds, args.repeats)
    print(f"torch_version={torch.__version__}")
    print(f"torch_threads={torch.get_num_threads()}")
    print(f"torch_ddpg_updates_per_s={ddpg:.1f}")
    print(f"torch_ddpg_frozen_critic_updates_per_s={ddpg_frozen:.1f}")
    print(f"torch_ppo_updates_per_s={ppo:.1f}")


if __name__ == "__main__":
    main()
