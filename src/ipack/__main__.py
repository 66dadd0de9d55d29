from ipack.cli.app import main

main()
