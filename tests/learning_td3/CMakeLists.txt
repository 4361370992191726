# Trains TD3 and DDPG on Pendulum-v1 (one test per algorithm and seed, about a minute each on one core).
rlrepro_gtest(learning_td3 LIBS rlrepro_train rlrepro_algos LABELS learning TIMEOUT 600)
