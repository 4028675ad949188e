# The DDPG of results/ (Table II): a small fast-learning variant of the code preset, actor and
# critic 2x256 (code: 2x512) and tau 0.005 (the paper's 0.001 learned nothing in 86 episodes).
base: ddpg_code.yaml
agent:
  actor_hidden: [256, 256]
  critic_hidden: [256, 256]
  tau: 0.005
