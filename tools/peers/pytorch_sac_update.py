#!/usr/bin/python3
"""Peer benchmark: one CleanRL-style SAC update in PyTorch, single-threaded, at the shapes of
`rlrepro bench update --algo sac` (17 observations, 6 actions, 256-256 ReLU, batch 256).

What one update is, as in CleanRL's sac_continuous_action.py (vwxyzjn/cleanrl): the twin soft-Q
critics' loss against the target critics and one Adam step on both; the actor's loss and one Adam
step; the temperature's loss and one Adam step (autotune); Polyak averaging of both target
critics (tau 0.005). CleanRL runs the actor and temperature step `policy_frequency` times every
`policy_frequency` updates, i.e. once per update on average, which is what is timed here.

Run with Debian's interpreter and package (python3-torch): /usr/bin/python3 tools/peers/pytorch_sac_update.py
It prints updates per second (best of --rounds) and the torch version and thread count.
"""
import argparse
import time

import torch
import torch.nn as nn
import torch.nn.functional as F


class SoftQ(nn.Module):
    def __init__(self, obs, act, hidden):
        super().__init__()
        self.fc1 = nn.Linear(obs + act, hidden)
        self.fc2 = nn.Linear(hidden, hidden)
        self.fc3 = nn.Linear(hidden, 1)

    def forward(self, x, a):
        x = torch.cat([x, a], 1)
        return self.fc3(F.relu(self.fc2(F.relu(self.fc1(x)))))


LOG_STD_MAX, LOG_STD_MIN = 2.0, -5.0


class Actor(nn.Module):
    def __init__(self, obs, act, hidden):
        super().__init__()
        self.fc1 = nn.Linear(obs, hidden)
        self.fc2 = nn.Linear(hidden, hidden)
        self.fc_mean = nn.Linear(hidden, act)
        self.fc_logstd = nn.Linear(hidden, act)

    def get_action(self, x):
        x = F.relu(self.fc2(F.relu(self.fc1(x))))
        mean = self.fc_mean(x)
        log_std = torch.tanh(self.fc_logstd(x))
        log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (log_std + 1)
        std = log_std.exp()
        normal = torch.distributions.Normal(mean, std)
        x_t = normal.rsample()
        y_t = torch.tanh(x_t)
        log_prob = normal.log_prob(x_t) - torch.log(1 - y_t.pow(2) + 1e-6)
        return y_t, log_prob.sum(1, keepdim=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--obs", type=int, default=17)
    ap.add_argument("--act", type=int, default=6)
    ap.add_argument("--hidden", type=int, default=256)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--updates", type=int, default=300, help="updates per round")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(1)
    gamma, tau = 0.99, 0.005
    actor = Actor(args.obs, args.act, args.hidden)
    qf1, qf2 = SoftQ(args.obs, args.act, args.hidden), SoftQ(args.obs, args.act, args.hidden)
    qf1_t, qf2_t = SoftQ(args.obs, args.act, args.hidden), SoftQ(args.obs, args.act, args.hidden)
    qf1_t.load_state_dict(qf1.state_dict())
    qf2_t.load_state_dict(qf2.state_dict())
    q_opt = torch.optim.Adam(list(qf1.parameters()) + list(qf2.parameters()), lr=1e-3)
    a_opt = torch.optim.Adam(actor.parameters(), lr=3e-4)
    target_entropy = -float(args.act)
    log_alpha = torch.zeros(1, requires_grad=True)
    alpha_opt = torch.optim.Adam([log_alpha], lr=1e-3)
    B = args.batch
    obs = torch.randn(B, args.obs)
    nobs = torch.randn(B, args.obs)
    acts = torch.rand(B, args.act) * 2 - 1
    rews = torch.randn(B)
    dones = torch.zeros(B)

    def update():
        alpha = log_alpha.exp().item()
        with torch.no_grad():
            na, nlp = actor.get_action(nobs)
            min_q = torch.min(qf1_t(nobs, na), qf2_t(nobs, na)) - alpha * nlp
            target = rews + (1 - dones) * gamma * min_q.view(-1)
        q1 = qf1(obs, acts).view(-1)
        q2 = qf2(obs, acts).view(-1)
        qf_loss = F.mse_loss(q1, target) + F.mse_loss(q2, target)
        q_opt.zero_grad()
        qf_loss.backward()
        q_opt.step()
        pi, lp = actor.get_action(obs)
        min_q_pi = torch.min(qf1(obs, pi), qf2(obs, pi))
        actor_loss = ((alpha * lp) - min_q_pi).mean()
        a_opt.zero_grad()
        actor_loss.backward()
        a_opt.step()
        with torch.no_grad():
            _, lp = actor.get_action(obs)
        alpha_loss = (-log_alpha.exp() * (lp + target_entropy)).mean()
        alpha_opt.zero_grad()
        alpha_loss.backward()
        alpha_opt.step()
        with torch.no_grad():
            for p, tp in zip(list(qf1.parameters()) + list(qf2.parameters()),
                             list(qf1_t.parameters()) + list(qf2_t.parameters())):
                tp.data.copy_(tau * p.data + (1 - tau) * tp.data)

    for _ in range(20):
        update()
    best = float("inf")
    for _ in range(args.rounds):
        t0 = time.perf_counter()
        for _ in range(args.updates):
            update()
        best = min(best, (time.perf_counter() - t0) / args.updates)
    print(f"pytorch {torch.__version__}, {torch.get_num_threads()} thread(s): CleanRL-style SAC update "
          f"{args.obs}/{args.act}, {args.hidden}-{args.hidden}, batch {B}: {1 / best:.1f} updates/s")


if __name__ == "__main__":
    main()
