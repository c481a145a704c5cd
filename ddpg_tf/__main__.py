from ddpg_tf.cli import main

main()
