from ddpg_tf.experiments.cli import main

main()
